# Stage model: finite-element drive train of one case at one torque, static solution
# (pipeline/stages/model.py), and the drive-train figure of each case (pipeline/stages/model_figure.py).
rule model:
    input:
        unpack(lambda w: wf.stiffness_inputs(STUDY, w)),
    output:
        wf.PATTERNS["model"],
    log:
        wf.log_pattern("model"),
    threads: wf.resources.threads("model")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("model", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        slice=lambda w: wf.slice_argument("model", STUDY, w),
        config=lambda w: wf.slice_hash("model", STUDY, w, RECORDED),
        code=wf.code("model"),
        stiffness=lambda w, input: wf.stiffness_arguments(input),
    shell:
        f"{PYTHON} -m pipeline.stages.model"
        " --slice {params.slice:q} --code {params.code}"
        " --stiffness {params.stiffness} --output {output:q} 2> {log:q}"


rule model_figure:
    input:
        lambda w: wf.figure_model_input(STUDY, w),
    output:
        report(wf.PATTERNS["model_figure"], caption="../report/captions/drivetrain.rst",
               category="Drive-train model", subcategory="{case}"),
    log:
        wf.log_pattern("model_figure"),
    threads: wf.resources.threads("model_figure")
    resources:
        mem_mb=lambda w, input: wf.resources.mem_mb("model_figure", STUDY, w, input.size_mb),
    conda:
        "../envs/pipeline.yaml"
    params:
        code=wf.code("model_figure"),
    shell:
        f"{PYTHON} -m pipeline.stages.model_figure"
        " --model {input:q} --output {output:q}"
        " 2> {log:q}"
