"""One module per `mill-console` subcommand: add_arguments(parser) and run(args) -> exit code."""
