# Stage spectra: magnitude/phase/level spectra, time histories, dominant lines and order
# tracks of one response file (pipeline/stages/spectra.py, built on pipeline/signal/), and in the
# same job the export of the bearing loads for housing FE/BEM models as CSV, NetCDF and
# Nastran bulk data, one file per format holding the speeds export.speeds_rpm
# (pipeline/stages/export.py).
rule spectra:
    input:
        response=wf.PATTERNS["response"],
    output:
        spectra=wf.PATTERNS["spectra"],
        export=directory(wf.PATTERNS["export"]),
    log:
        wf.log_pattern("spectra"),
    threads: wf.resources.threads("spectra")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("spectra", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("spectra", STUDY, w),
        config=lambda w: wf.slice_hash("spectra", STUDY, w, RECORDED),
        code=wf.code("spectra"),
        torque=lambda w: wf.torque_value(STUDY, w),
    shell:
        f"{PYTHON} -m pipeline.stages.spectra"
        " --input {input.response:q} --slice {params.slice:q}"
        " --code {params.code} --output {output.spectra:q} --export {output.export:q}"
        " --case {wildcards.case} --torque {params.torque} 2> {log:q}"
