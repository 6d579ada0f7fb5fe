"""One module per ``ftac`` subcommand (see :mod:`cosim.cli`)."""
