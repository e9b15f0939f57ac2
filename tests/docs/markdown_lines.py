"""The lines of a Markdown file with the fenced code block each belongs to, for the docs checks."""
import re

FENCE = re.compile(r"^\s*(```|~~~)(\S*)")


def markdown_lines(path):
    """(line number, text, block) of every line of `path` but the fences: block is None outside
    fenced code blocks, else the block's language ("" for a block without one) and its first
    line number, so consecutive blocks of one language tell apart."""
    block = None
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        fence = FENCE.match(line)
        if fence:
            block = (fence.group(2), number + 1) if block is None else None
            continue
        yield number, line, block
