# Stage findings: the worst bearing-load lines of the study and the modes that drive them,
# results/report/findings.nc and .csv, and the overall dynamic level per bearing
# (pipeline/stages/findings.py).
rule findings:
    input:
        wf.findings_inputs(STUDY),
    output:
        findings=wf.PATTERNS["findings"],
        csv=wf.PATTERNS["findings_csv"],
        bearings=wf.PATTERNS["findings_bearings_csv"],
    log:
        "results/logs/findings.log",
    threads: wf.resources.threads("findings")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("findings", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("findings", STUDY, w),
        config=lambda w: wf.slice_hash("findings", STUDY, w, RECORDED),
        code=wf.code("findings"),
    shell:
        f"{PYTHON} -m pipeline.stages.findings"
        " --slice {params.slice:q} --results . --code {params.code}"
        " --output {output.findings:q} --csv {output.csv:q}"
        " --bearings-csv {output.bearings:q} 2> {log:q}"
