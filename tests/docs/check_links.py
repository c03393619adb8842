#!/usr/bin/env python3
"""Check navmc's documentation links and equation citations (stdlib only).

usage: check_links.py [--root DIR] [--expect-fail] [--verbose]

1. Every relative link in README.md and docs/*.md, inline `[text](path)`,
   `[text](path#anchor)`, `![alt](path)` or a reference definition
   `[label]: path`, must name a file or directory that exists inside the root;
   an `#anchor` into a Markdown file (or `#anchor` alone, into the same file)
   must match the GitHub slug of one of its headings. http(s):// and mailto:
   links are skipped, and so is everything inside code spans and fenced code
   blocks.
2. Every citation `EQUATIONS.md "Section"` (or `docs/EQUATIONS.md "Section"`)
   in the C++ sources under nav sim engine analysis app mpi config study
   (those that exist) must name a heading of docs/EQUATIONS.md: the heading
   itself, or the leading words of exactly one heading. A citation may wrap
   onto the next comment line.

Prints one line `file:line: message` per problem and exits 1 if there is any.
With --expect-fail the verdict is inverted (for a fixture of broken links):
exit 0 only if problems were found and, when ROOT/expected.txt exists, the
`file:line` of the problems are exactly the lines it lists.
"""

import argparse
import os
import re
import sys
import unicodedata
from urllib.parse import unquote

DOC_GLOBS = ("README.md", "docs")
SOURCE_DIRS = ("nav", "sim", "engine", "analysis", "app", "mpi", "config", "study")
SOURCE_EXTS = (".hpp", ".cpp", ".h", ".cc")
EQUATIONS = os.path.join("docs", "EQUATIONS.md")

FENCE = re.compile(r"^\s{0,3}(```|~~~)")
ATX = re.compile(r"^\s{0,3}(#{1,6})[ \t]+(.*?)(?:[ \t]+#+)?[ \t]*$")
INLINE_LINK = re.compile(r"!?\[((?:[^\[\]]|\[[^\[\]]*\])*)\]\(\s*(<[^>]*>|[^\s()]*(?:\([^\s()]*\)[^\s()]*)*)(?:\s+(?:\"[^\"]*\"|'[^']*'))?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[([^\]]+)\]:\s*(<[^>]*>|\S+)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
CITATION = re.compile(r'(?:docs/)?EQUATIONS\.md "')
COMMENT_LEAD = re.compile(r"^\s*(?://+!?|/?\*+|#)?\s*")


def slug(heading):
    """GitHub's anchor of a heading's text (without the duplicate suffix)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    text = CODE_SPAN.sub(lambda m: m.group(2), text)
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML
    text = text.strip().lower()
    out = []
    for ch in text:
        if ch == " ":
            out.append("-")
        elif ch in "-_" or unicodedata.category(ch)[0] in "LN" or unicodedata.category(ch) == "Mn":
            out.append(ch)
    return "".join(out)


def heading_text(heading):
    """The rendered text of a heading (code spans and links as plain text)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = CODE_SPAN.sub(lambda m: m.group(2), text)
    return " ".join(text.split())


def markdown_lines(path):
    """(line number, text) of the lines outside fenced code blocks."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    fence = None
    for n, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if m:
            if fence is None:
                fence = m.group(1)
                continue
            if line.strip().startswith(fence):
                fence = None
                continue
        if fence is None:
            yield n, line


def headings(path):
    """Heading texts and GitHub anchors of a Markdown file, in order."""
    texts, anchors, seen = [], set(), {}
    for _, line in markdown_lines(path):
        m = ATX.match(line)
        if not m:
            continue
        texts.append(heading_text(m.group(2)))
        base = slug(m.group(2))
        k = seen.get(base, 0)
        seen[base] = k + 1
        anchors.add(base if k == 0 else f"{base}-{k}")
    return texts, anchors


class Checker:
    def __init__(self, root, verbose=False):
        self.root = os.path.realpath(root)
        self.verbose = verbose
        self.problems = []  # (relative path, line, message)
        self.links = 0
        self.citations = 0
        self._headings = {}

    def rel(self, path):
        return os.path.relpath(path, self.root)

    def problem(self, path, line, message):
        self.problems.append((self.rel(path), line, message))

    def heading_info(self, path):
        if path not in self._headings:
            self._headings[path] = headings(path)
        return self._headings[path]

    def doc_files(self):
        files = []
        readme = os.path.join(self.root, "README.md")
        if os.path.isfile(readme):
            files.append(readme)
        docs = os.path.join(self.root, "docs")
        if os.path.isdir(docs):
            files += [os.path.join(docs, f) for f in sorted(os.listdir(docs)) if f.endswith(".md")]
        return files

    def check_target(self, path, line, target):
        if target.startswith("<") and target.endswith(">"):
            target = target[1:-1]
        if re.match(r"(?i)^(https?://|mailto:)", target):
            return
        self.links += 1
        file_part, _, anchor = target.partition("#")
        file_part = unquote(file_part)
        if file_part == "":
            dest = path
        elif file_part.startswith("/"):
            dest = os.path.join(self.root, file_part.lstrip("/"))
        else:
            dest = os.path.join(os.path.dirname(path), file_part)
        dest = os.path.realpath(dest)
        if os.path.commonpath([dest, self.root]) != self.root:
            self.problem(path, line, f"link '{target}' points outside the repository")
            return
        if not os.path.exists(dest):
            self.problem(path, line, f"link '{target}': no such file or directory {self.rel(dest)}")
            return
        if anchor and dest.endswith(".md") and os.path.isfile(dest):
            _, anchors = self.heading_info(dest)
            if unquote(anchor).lower() not in anchors:
                self.problem(path, line, f"link '{target}': {self.rel(dest)} has no heading with anchor #{anchor}")

    def check_markdown(self, path):
        for n, line in markdown_lines(path):
            m = REF_DEF.match(line)
            if m:
                self.check_target(path, n, m.group(2))
                continue
            text = CODE_SPAN.sub(lambda c: " " * len(c.group(0)), line)
            for m in INLINE_LINK.finditer(text):
                self.check_target(path, n, m.group(2))

    def check_citations(self):
        eq = os.path.join(self.root, EQUATIONS)
        texts = self.heading_info(eq)[0] if os.path.isfile(eq) else None
        for d in SOURCE_DIRS:
            top = os.path.join(self.root, d)
            if not os.path.isdir(top):
                continue
            for dirpath, dirnames, filenames in os.walk(top):
                dirnames.sort()
                for name in sorted(filenames):
                    if name.endswith(SOURCE_EXTS):
                        self.check_source(os.path.join(dirpath, name), texts)

    def check_source(self, path, texts):
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        for i, line in enumerate(lines):
            for m in CITATION.finditer(line):
                section = self.citation_text(lines, i, m.end())
                self.citations += 1
                if section is None:
                    self.problem(path, i + 1, "EQUATIONS.md citation without a closing quote")
                    continue
                if texts is None:
                    self.problem(path, i + 1, f'cites EQUATIONS.md "{section}" but {EQUATIONS} does not exist')
                    continue
                if section in texts:
                    continue
                prefixed = [t for t in texts if t.startswith(section + " ")]
                if len(prefixed) == 1:
                    if self.verbose:
                        print(f'{self.rel(path)}:{i + 1}: note: "{section}" taken as "{prefixed[0]}"')
                    continue
                why = f"the leading words of {len(prefixed)} headings" if prefixed else "no such heading"
                self.problem(path, i + 1, f'cites EQUATIONS.md "{section}": {why} in {EQUATIONS}')

    @staticmethod
    def citation_text(lines, i, start):
        """The quoted section name from lines[i][start:], joined over at most 3 lines."""
        parts, rest = [], lines[i][start:]
        for j in range(i, min(i + 3, len(lines))):
            if j > i:
                rest = COMMENT_LEAD.sub("", lines[j], count=1)
            end = rest.find('"')
            if end >= 0:
                parts.append(rest[:end])
                return " ".join(" ".join(parts).split())
            parts.append(rest)
        return None

    def run(self):
        for path in self.doc_files():
            self.check_markdown(path)
        self.check_citations()
        for rel, line, message in self.problems:
            print(f"{rel}:{line}: {message}")
        print(f"check_links: {self.links} links in {len(self.doc_files())} Markdown files, "
              f"{self.citations} EQUATIONS.md citations, {len(self.problems)} problems")
        return self.problems


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--root", default=os.path.join(here, "..", ".."), help="repository root (default: this script's ../..)")
    p.add_argument("--expect-fail", action="store_true", help="succeed only if problems are found (fixture mode)")
    p.add_argument("--verbose", action="store_true", help="also report citations resolved by their leading words")
    a = p.parse_args(argv)
    if not os.path.isdir(a.root):
        print(f"check_links: no such directory {a.root}", file=sys.stderr)
        return 2
    checker = Checker(a.root, a.verbose)
    problems = checker.run()
    if not a.expect_fail:
        return 1 if problems else 0
    if not problems:
        print("check_links: --expect-fail, but no problem was found", file=sys.stderr)
        return 1
    expected_file = os.path.join(checker.root, "expected.txt")
    if os.path.isfile(expected_file):
        with open(expected_file, encoding="utf-8") as f:
            expected = {l.strip() for l in f if l.strip() and not l.startswith("#")}
        found = {f"{rel}:{line}" for rel, line, _ in problems}
        if found != expected:
            for loc in sorted(expected - found):
                print(f"check_links: expected a problem at {loc}, none reported", file=sys.stderr)
            for loc in sorted(found - expected):
                print(f"check_links: unexpected problem at {loc}", file=sys.stderr)
            return 1
    print("check_links: the broken links were detected, as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
