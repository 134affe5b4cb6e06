# Default Snakemake profile of the workflow (used automatically as the workflow profile).
#
# Snakemake reads the --configfile files before the Snakefile runs (a missing file: a
# traceback; a YAML error: no file, no line). This profile is read before them: its
# definitions (YTE, run once by `snakemake` itself, not by the jobs) parse the command line
# with Snakemake's own parser and check every --configfile strictly with the workflow's own
# `pipeline` package (the Snakefile's folder first on sys.path, as Snakemake puts it):
# pipeline.workflow.check_configfiles.
__use_yte__: true
__definitions__:
  - |
    import sys
    from pathlib import Path
    from snakemake.api import resolve_snakefile
    from snakemake.cli import get_argument_parser
    _args = get_argument_parser().parse_known_args(sys.argv[1:])[0]
    if _args.configfile:
        _folder = str(Path(resolve_snakefile(_args.snakefile, allow_missing=True)).parent)
        if _folder not in sys.path:
            sys.path.insert(0, _folder)
        from pipeline.workflow import check_configfiles
        check_configfiles(_args.configfile)
cores: all
rerun-triggers: [mtime, params, input, software-env, code]
printshellcmds: false
show-failed-logs: true
