#!/usr/bin/env python3
"""Checks the relative links of Markdown files: every [text](target) and ![alt](target) outside
code blocks must name an existing file or folder (relative to the file), and a #anchor must be a
heading of the target (GitHub's rule: lower case, punctuation but '-' and '_' removed, spaces ->
'-'). Links with a scheme (https:, mailto:) are not checked.

  python3 scripts/check_links.py [FILE.md ...]    (default: every *.md tracked by git)

Prints one line per broken link (file:line: target: problem) and exits 1 if there is any.
"""
import os
import re
import subprocess
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def anchors(path):
    out = set()
    in_code = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
            m = None if in_code else re.match(r"#+\s+(.*)", line)
            if m:
                out.add(re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-"))
    return out


def broken_links(path):
    in_code = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.startswith("```"):
                in_code = not in_code
            if in_code:
                continue
            for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
                if re.match(r"[a-zA-Z][a-zA-Z+.-]*:", target):
                    continue
                file, _, anchor = target.partition("#")
                resolved = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
                if not os.path.exists(resolved):
                    yield f"{path}:{number}: {target}: no such file"
                elif anchor and (not resolved.endswith(".md") or anchor not in anchors(resolved)):
                    yield f"{path}:{number}: {target}: no heading #{anchor} in {resolved}"


def main(argv):
    files = argv or subprocess.run(["git", "ls-files", "*.md"], capture_output=True, text=True, check=True).stdout.split()
    problems = [p for f in files for p in broken_links(f)]
    for p in problems:
        print(p)
    print(f"{len(files)} file(s), {len(problems)} broken link(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
