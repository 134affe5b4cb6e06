# Stage stiffness: mesh stiffness k(T, θ1) by central differences, Fourier series in mesh order
# (pipeline/stages/stiffness.py).
rule stiffness:
    input:
        ste=wf.PATTERNS["ste"],
    output:
        wf.PATTERNS["stiffness"],
    log:
        wf.log_pattern("stiffness"),
    threads: wf.resources.threads("stiffness")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("stiffness", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("stiffness", STUDY, w),
        config=lambda w: wf.slice_hash("stiffness", STUDY, w, RECORDED),
        code=wf.code("stiffness"),
    shell:
        f"{PYTHON} -m pipeline.stages.stiffness"
        " --ste {input.ste:q} --slice {params.slice:q}"
        " --code {params.code} --output {output:q} 2> {log:q}"


rule ste_figure:
    input:
        unpack(lambda w: wf.ste_figure_inputs(STUDY, w)),
    output:
        report(wf.PATTERNS["ste_figure"], caption="../report/captions/ste_stiffness.rst",
               category="STE and mesh stiffness", subcategory="{case}"),
    log:
        wf.log_pattern("ste_figure"),
    threads: wf.resources.threads("ste_figure")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("ste_figure", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        code=wf.code("ste_figure"),
    shell:
        f"{PYTHON} -m pipeline.stages.ste_figure"
        " --stiffness {input.stiffness:q} --ste {input.ste:q}"
        " --title 'Mesh {wildcards.mesh}, case {wildcards.case}' --output {output:q} 2> {log:q}"
