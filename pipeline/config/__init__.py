"""Study configuration loading (infrastructure layer): the one error type of a configuration
(:mod:`pipeline.config.errors`), YAML reading, case merging and JSON-schema validation with
defaults (:mod:`pipeline.config.load`), and the key table of ``config/README.md``
(:mod:`pipeline.config.schema_doc`). The semantic checks, cases, slices and typed specs of a
study are the study layer's (:mod:`pipeline.study`)."""
