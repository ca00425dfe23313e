"""CLI subcommands: each module has ``add_arguments(parser)`` and ``run(args) -> exit code``.

Heavy imports (mujoco, ompl) happen inside ``run`` so that argument parsing stays fast.
"""
