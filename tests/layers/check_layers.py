#!/usr/bin/python3
"""Checks every #include of the tree against the layer table (tests/layers/layers.txt).

Usage: check_layers.py SOURCE_DIR [--table FILE] [--public-include DIR]

SOURCE_DIR   the project root; daemon/, clients/, proto_lcm/, sim/ and tests/ are scanned.
--table      the layer table (default: SOURCE_DIR/tests/layers/layers.txt).
--public-include  the build tree's public include root (BUILD/include): uvd/client.h and the
             other installed names are links there to the headers they install.

Prints one line per wrong-way include, `FILE:LINE: ...` naming the rule it breaks, and exits 1
if there is any; exits 0 with a one-line summary otherwise.
"""
import argparse
import os
import re
import sys

SCANNED = ("daemon", "clients", "proto_lcm", "sim", "tests")
SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".c", ".h.in", ".cpp.in")
PUBLIC = "<public>"
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def read_table(path):
    """Returns {layer: (allowed set, line number)}."""
    rules = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#") or line[0].isspace():
                continue
            layer, sep, allowed = line.partition(":")
            layer = layer.strip().rstrip("/")
            if not sep or not layer:
                sys.exit(f"{path}:{number}: a rule is `LAYER: WHAT IT MAY INCLUDE`")
            if layer in rules:
                sys.exit(f"{path}:{number}: {layer} has a rule already (line {rules[layer][1]})")
            names = set(allowed.split()) - {"-"}
            rules[layer] = (names, number)
    for layer, (allowed, number) in rules.items():
        for name in allowed:
            if name != PUBLIC and name not in rules:
                sys.exit(f"{path}:{number}: {layer} names {name}, which has no rule")
    return rules


def layer_of(path, rules):
    """The longest layer holding `path` (relative to the root), or None."""
    best = None
    for layer in rules:
        if path == layer or path.startswith(layer + "/"):
            if best is None or len(layer) > len(best):
                best = layer
    return best


def resolve(name, including_dir, root, public_dir):
    """Returns (the file the include reaches, relative to root, or None; whether it is public)."""
    parts = name.split("/")
    # The generated message types: uvd/<type>.hpp, bot_core/<type>.hpp.
    if len(parts) == 2 and parts[0] in ("uvd", "bot_core") and parts[1].endswith(".hpp"):
        lcm = os.path.join("proto_lcm", parts[0], parts[1][: -len(".hpp")] + ".lcm")
        if os.path.isfile(os.path.join(root, lcm)):
            return lcm, True
    # The other installed names, links in the build tree's public include root.
    if parts[0] == "uvd" and public_dir:
        link = os.path.join(public_dir, name)
        if os.path.exists(link):
            return os.path.relpath(os.path.realpath(link), os.path.realpath(root)), True
    # The project's own spelling, from the root; then relative to the including file.
    for base in (root, os.path.join(root, including_dir)):
        candidate = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(candidate):
            return os.path.relpath(candidate, root), False
    return None, False


def is_project_name(name):
    return name.split("/")[0] in SCANNED + ("uvd", "bot_core")


def scan(root):
    for top in SCANNED:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs.sort()
            for file in sorted(files):
                if file.endswith(SUFFIXES):
                    yield os.path.relpath(os.path.join(folder, file), root)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("root")
    parser.add_argument("--table")
    parser.add_argument("--public-include")
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    table = args.table or os.path.join(root, "tests", "layers", "layers.txt")
    table_name = os.path.relpath(table, root) if table.startswith(root) else table
    rules = read_table(table)

    errors = []
    files = includes = 0
    for path in scan(root):
        files += 1
        layer = layer_of(path, rules)
        if layer is None:
            errors.append(f"{path}:1: no layer holds this file: give its folder a rule in "
                          f"{table_name}")
            continue
        allowed, rule_line = rules[layer]
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                bracket, name = match.groups()
                if bracket == "<" and not is_project_name(name):
                    continue  # a system or third-party header
                includes += 1
                target, public = resolve(name, os.path.dirname(path), root, args.public_include)
                spelled = f'"{name}"' if bracket == '"' else f"<{name}>"
                if target is None:
                    errors.append(f"{path}:{number}: #include {spelled} reaches no file of the "
                                  f"tree (nor a generated message type or public name"
                                  + ("" if args.public_include else ", without --public-include")
                                  + ")")
                    continue
                to = layer_of(target, rules)
                rule = f"{table_name}:{rule_line}: {layer}: {' '.join(sorted(allowed)) or '-'}"
                if to == layer:
                    continue
                if PUBLIC in allowed:
                    if not public:
                        errors.append(f"{path}:{number}: #include {spelled} is not a public "
                                      f"name; {layer} may include the installed names only "
                                      f"({rule})")
                    continue
                if to is None:
                    errors.append(f"{path}:{number}: #include {spelled} reaches {target}, "
                                  f"which no layer holds")
                elif to not in allowed:
                    errors.append(f"{path}:{number}: #include {spelled}: {layer} may not "
                                  f"include {to} (rule {rule})")
    for error in errors:
        print(error)
    if errors:
        print(f"check_layers: {len(errors)} wrong-way include(s) in {files} files; fix the "
              f"include, or the table if the layers really changed")
        return 1
    print(f"check_layers: ok, {includes} project includes in {files} files follow "
          f"{table_name} ({len(rules)} layers)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
