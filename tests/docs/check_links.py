#!/usr/bin/env python3
"""Every relative link in README.md and docs/*.md points to a file that exists and, with a
#fragment, to a heading of that file (GitHub's anchors: lower case, punctuation dropped, spaces
as hyphens, repeats numbered). Usage: check_links.py SOURCE_DIR. Exit 1 naming each broken link."""
import pathlib
import re
import sys

from markdown_lines import markdown_lines

LINK = re.compile(r"\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def prose_lines(path):
    """(line number, text) of every line outside fenced code blocks."""
    return ((number, line) for number, line, block in markdown_lines(path) if block is None)


def anchors(path):
    """The anchors GitHub gives the headings of `path`."""
    seen = {}
    result = set()
    for _, line in prose_lines(path):
        match = HEADING.match(line)
        if not match:
            continue
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", match.group(2))  # a link's text only
        slug = re.sub(r"[^\w\- ]", "", text.lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        result.add(slug if count == 0 else f"{slug}-{count}")
    return result


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    broken = []
    checked = 0
    for page in pages:
        for number, line in prose_lines(page):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                checked += 1
                file_part, _, fragment = target.partition("#")
                linked = (page.parent / file_part).resolve() if file_part else page
                where = f"{page.relative_to(root)}:{number}: {target}"
                if not linked.exists():
                    broken.append(f"{where}: no file {linked.relative_to(root)}")
                elif fragment and (linked.suffix != ".md" or fragment not in anchors(linked)):
                    broken.append(f"{where}: no heading #{fragment} in {linked.relative_to(root)}")
    for line in broken:
        print(line)
    if broken:
        print(f"check_links: {len(broken)} of {checked} relative links are broken")
        return 1
    print(f"check_links: {checked} relative links in {len(pages)} pages, all good")
    return 0


if __name__ == "__main__":
    sys.exit(main())
