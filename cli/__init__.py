"""The svgshade command line: a few options around one library call per command.

Installed as the ``svgshade_cli`` package (its source folder is ``cli/``).
"""
