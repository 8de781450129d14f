#!/usr/bin/env python3
"""Writes the rangebrep(1) man page from the command line's own --help
(the top level's and every command's), so the two cannot disagree.

Usage: make-man.py PATH/TO/rangebrep OUT.1
"""

import re
import subprocess
import sys


def help_text(cli, *command):
    run = subprocess.run([cli, *command, "--help"], capture_output=True,
                         text=True, check=True)
    # CLI11 names the program by the path it was run as.
    return run.stdout.replace(cli, "rangebrep")


def roff(text):
    """Verbatim text, escaped for roff."""
    lines = []
    for line in text.rstrip("\n").split("\n"):
        line = line.replace("\\", "\\e").replace("-", "\\-")
        if line.startswith((".", "'")):
            line = "\\&" + line
        lines.append(line)
    return "\n".join(lines)


def main(cli, out):
    top = help_text(cli)
    version = subprocess.run([cli, "--version"], capture_output=True,
                             text=True, check=True).stdout.split()[-1]
    commands = re.findall(r"^  ([a-z]+)  +(.*)$",
                          top.split("Subcommands:")[1], re.M)
    page = [
        f'.TH RANGEBREP 1 "" "rangebrep {version}" "User Commands"',
        ".SH NAME",
        "rangebrep \\- exact boundary representations of polyhedral "
        "objects from range images",
        ".SH SYNOPSIS",
        ".B rangebrep",
        ".I command",
        "[\\fIoptions\\fR]",
        ".SH DESCRIPTION",
        "rangebrep turns a range image of polyhedral objects into an exact "
        "boundary representation: faces, edges and vertices, their "
        "geometry and topology, and a closed solid. Combinatorial decisions "
        "use exact arithmetic; each output coordinate is the exact value "
        "rounded once.",
        ".SH COMMANDS",
    ]
    for name, _ in commands:
        page += [f".SS {name}", ".nf",
                 roff(help_text(cli, name)), ".fi"]
    page += [
        ".SH EXIT STATUS",
        ".TP", "0", "done",
        ".TP", "1", "the input was good but the job could not be done "
        "(no planar face found, an image of a batch failed, ...)",
        ".TP", "2", "bad input or usage: one message names the file and "
        "the problem, and no output file is written",
        ".SH SEE ALSO",
        "The README of the rangebrep sources: formats, examples, figures.",
        "",
    ]
    with open(out, "w") as f:
        f.write("\n".join(page))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
