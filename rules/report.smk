# Stage report: results/report/index.html, self-contained, for every case (pipeline/stages/report.py).
rule report:
    input:
        wf.report_inputs(STUDY),
    output:
        report(wf.PATTERNS["report"], caption="../report/captions/report.rst",
               category="Study report"),
    log:
        "results/logs/report.log",
    threads: wf.resources.threads("report")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("report", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        study=wf.report_argument(STUDY),
        config=wf.report_hash(STUDY),
        code=wf.code("report"),
    shell:
        f"{PYTHON} -m pipeline.stages.report"
        " --study {params.study:q} --results ."
        " --code {params.code} --output {output:q} 2> {log:q}"
