#!/usr/bin/env python3
"""Every shell command in the ```sh blocks of README.md and docs/*.md gives its environment to
the programs it runs. `NAME=VALUE cmd $(other)` does not: the assignment reaches `cmd` only,
while the shell expands `$(other)` (or `other` in backquotes) before, without it. The README's
`PKG_CONFIG_PATH=... g++ app.cpp $(pkg-config --cflags --libs uvd-client)` failed that way
(issue 22): pkg-config never saw the path. Such a line wants `export NAME=VALUE` first.
Usage: check_shell_env.py SOURCE_DIR. Exit 1 naming each such command; it first checks itself
on known lines, so a checker that finds nothing fails too."""
import pathlib
import re
import sys

from markdown_lines import markdown_lines

SHELL_BLOCKS = {"sh", "bash", "shell", "console", ""}  # "": a block without a language
ASSIGNMENT = re.compile(r"""[A-Za-z_][A-Za-z0-9_]*=(?:"[^"]*"|'[^']*'|\$\([^)]*\)|[^\s;&|])*""")


def shell_lines(path):
    """(line number, logical line) of every line in a shell block, continuations joined."""
    pending, start, pending_block = "", 0, None
    for number, line, block in markdown_lines(path):
        if block is None or block[0] not in SHELL_BLOCKS:
            continue
        if block != pending_block:
            pending, pending_block = "", block  # a continuation never crosses a fence
        if not pending:
            start = number
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        yield start, pending + line
        pending = ""


def simple_commands(line):
    """The simple commands of `line`: split at ; && || | outside quotes and $( ), without the
    comment."""
    commands, current = [], ""
    quote, depth, i = None, 0, 0
    while i < len(line):
        c = line[i]
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif line.startswith("$(", i):
            depth += 1
            current += "$("
            i += 2
            continue
        elif c == ")" and depth:
            depth -= 1
        elif depth == 0 and c == "#" and (not current or current[-1].isspace()):
            break
        elif depth == 0 and c in ";&|":
            commands.append(current)
            current = ""
            while i + 1 < len(line) and line[i + 1] in "&|":
                i += 1
            i += 1
            continue
        current += c
        i += 1
    commands.append(current)
    return [c.strip() for c in commands if c.strip()]


def problem(command):
    """Why `command` does not give its assignments to its substitutions, or None."""
    words = command
    names = []
    while True:
        match = ASSIGNMENT.match(words)
        if not match or (match.end() < len(words) and not words[match.end()].isspace()):
            break
        names.append(match.group(0).split("=", 1)[0])
        words = words[match.end():].lstrip()
    if not names or not words:  # no assignment, or assignments only (they set shell variables)
        return None
    if "$(" not in words and "`" not in words:
        return None
    program = words.split()[0]
    return (f"{', '.join(names)} reaches `{program}` only, not the command substitution the "
            f"shell expands before it: `export {names[0]}=...` on a line of its own")


def self_test():
    bad = ["PKG_CONFIG_PATH=/opt/uvd/lib/pkgconfig g++ app.cpp $(pkg-config --libs uvd-client)",
           "cd x && A=1 B='two words' cc `foo-config --cflags`",
           "X=1 run $(other) | tee log"]
    good = ["export PKG_CONFIG_PATH=/opt/uvd/lib/pkgconfig",
            "g++ -std=c++17 app.cpp $(pkg-config --cflags --libs uvd-client)",
            "UVD_MODEL_DIR=/models build/bin/uvd embed --video a.mp4   # $(not code)",
            "out=$(mktemp -d)",
            "PYTHONPATH=build/python python3 -c 'import uvdpy'"]
    wrong = [line for line in bad if not any(problem(c) for c in simple_commands(line))]
    wrong += [line for line in good if any(problem(c) for c in simple_commands(line))]
    for line in wrong:
        print(f"check_shell_env: self-test misjudges: {line}")
    return not wrong


def main():
    if not self_test():
        return 1
    root = pathlib.Path(sys.argv[1]).resolve()
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    found = []
    checked = 0
    for page in pages:
        for number, line in shell_lines(page):
            for command in simple_commands(line):
                checked += 1
                why = problem(command)
                if why:
                    found.append(f"{page.relative_to(root)}:{number}: {command}\n  {why}")
    for text in found:
        print(text)
    if found:
        print(f"check_shell_env: {len(found)} of {checked} shell commands lose their environment")
        return 1
    print(f"check_shell_env: {checked} shell commands in {len(pages)} pages, all good")
    return 0


if __name__ == "__main__":
    sys.exit(main())
