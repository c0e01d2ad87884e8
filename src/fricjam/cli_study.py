"""Subcommands ``dataset`` and ``figure`` (filled in by the workflow issue)."""


def add_commands(sub):
    return None
