# Stage response: steady-state response and bearing loads over one speed block
# (pipeline/stages/response.py).
rule response:
    input:
        model=wf.PATTERNS["model"],
        basis=wf.PATTERNS["basis"],
    output:
        wf.PATTERNS["response"],
    log:
        wf.log_pattern("response"),
    threads: wf.resources.threads("response")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("response", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("response", STUDY, w),
        config=lambda w: wf.slice_hash("response", STUDY, w, RECORDED),
        code=wf.code("response"),
    shell:
        f"{PYTHON} -m pipeline.stages.response"
        " --slice {params.slice:q} --code {params.code}"
        " --model {input.model:q} --basis {input.basis:q} --output {output:q} 2> {log:q}"
