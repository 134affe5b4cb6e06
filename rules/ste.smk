# Stage ste: loaded static transmission error of one mesh at T and T ± ΔT (pipeline/stages/ste.py).
rule ste:
    input:
        table=lambda w: wf.table_input(STUDY, w),
    output:
        wf.PATTERNS["ste"],
    log:
        wf.log_pattern("ste"),
    threads: wf.resources.threads("ste")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("ste", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("ste", STUDY, w),
        config=lambda w: wf.slice_hash("ste", STUDY, w, RECORDED),
        code=lambda w: wf.code("ste", STUDY, w),
        table=lambda w, input: wf.table_argument(input.table),
    shell:
        f"{PYTHON} -m pipeline.stages.ste"
        " --slice {params.slice:q} --code {params.code}"
        " --output {output:q} {params.table} 2> {log:q}"
