# Stage modes: modes of the mean system, mode indicators, Campbell diagram and critical speeds
# (pipeline/stages/modes.py).
rule modes:
    input:
        model=wf.PATTERNS["model"],
        basis=wf.PATTERNS["basis"],
    output:
        modes=wf.PATTERNS["modes"],
        figure=report(wf.PATTERNS["modes_figure"],
                      caption="../report/captions/critical_modes.rst",
                      category="Critical modes", subcategory="{case}"),
    log:
        wf.log_pattern("modes"),
    threads: wf.resources.threads("modes")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("modes", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("modes", STUDY, w),
        config=lambda w: wf.slice_hash("modes", STUDY, w, RECORDED),
        code=wf.code("modes"),
    shell:
        f"{PYTHON} -m pipeline.stages.modes"
        " --slice {params.slice:q} --code {params.code}"
        " --model {input.model:q} --basis {input.basis:q} --output {output.modes:q}"
        " --figure {output.figure:q}"
        " 2> {log:q}"
