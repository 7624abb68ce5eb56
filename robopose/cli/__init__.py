"""The ``robopose`` command line: one module per subcommand, wired in :mod:`robopose.cli.main`."""
