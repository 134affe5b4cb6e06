# Stage basis: group damping (damping.modal_ratio, damping.rayleigh_stiffness) and the
# mean-system modes of one case at one torque, read by the modes and response stages
# (pipeline/stages/basis.py).
rule basis:
    input:
        model=wf.PATTERNS["model"],
    output:
        wf.PATTERNS["basis"],
    log:
        wf.log_pattern("basis"),
    threads: wf.resources.threads("basis")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("basis", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("basis", STUDY, w),
        config=lambda w: wf.slice_hash("basis", STUDY, w, RECORDED),
        code=wf.code("basis"),
    shell:
        f"{PYTHON} -m pipeline.stages.basis"
        " --slice {params.slice:q} --code {params.code}"
        " --model {input.model:q} --output {output:q} 2> {log:q}"
