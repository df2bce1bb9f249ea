"""Command-line options of the benchmark scripts: `--name value` pairs."""


def option(args, name, default):
    """The value after `name` in args (both removed from args), or default."""
    if name in args:
        i = args.index(name)
        value = args[i + 1]
        del args[i:i + 2]
        return value
    return default
