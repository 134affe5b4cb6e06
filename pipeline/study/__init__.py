"""The study layer: a validated configuration turned into what the stages read.

Between the physics packages (below) and the stages (above): the study and its cases
(:mod:`~pipeline.study.cases`), the semantic checks (:mod:`~pipeline.study.checks`), where the
parts sit and how they turn (:mod:`~pipeline.study.layout`), the config slices of every stage
(:mod:`~pipeline.study.slices`), and the typed inputs of the physics: the drive train
(its frozen SI spec :mod:`~pipeline.study.train_spec`, built by :mod:`~pipeline.study.train`),
the ste stage's inputs (:mod:`~pipeline.study.ste_inputs`: measuring geometry and excitation),
the gear pair of the tooth-contact model (:mod:`~pipeline.study.pair`) and the group damping
(:mod:`~pipeline.study.damping`).
Nothing here imports a stage (docs/architecture.md §4).
"""
