#!/usr/bin/env python3
"""Checks that the documentation's links and repository paths exist (a test layer of scripts/test.sh).

Run from anywhere: `python3 scripts/check_links.py`. Prints every broken reference as
`file:line: what`, then one summary line `links: N passed, M failed`; exits 1 on any failure.
Python 3.11 standard library only.

What is checked, and the rules that keep it free of false positives:

1. Markdown files: README.md and docs/*.md (top level of docs/ only; docs/accuracy/ holds
   generated copies).
   a. Links `[text](target)` and images `![alt](target)` outside code: the target, with any
      `#anchor` or `?query` and an optional "title" stripped, must exist relative to the file.
      Skipped: targets with a scheme (http:, https:, mailto:, …) and pure `#anchor` links.
   b. Repository paths named in the text, in backticks or plain: a token counts as a repository
      path only if its first component is an existing top-level directory of the repository
      (src, web, docs, tests, scripts, assets, .ci, …; never target, runs, dist, node_modules,
      which are build or run output), optionally written with a leading `./`, and not preceded
      by a letter, digit, `/`, `.` or `-` (so `../shared/…`, URLs and `stokesbed-web/src` are not
      paths). Trailing `.,:;!?` is punctuation, not part of the path. A trailing `/` names a
      directory. Skipped: tokens with glob or placeholder characters (`*`, `?`, `{`, `<`, `$`, `%`,
      `...`, `…`), e.g. `assets/lessons/*.json` or `web/src/...`.
   c. Fenced code blocks are examples (directory trees whose indented entries are relative to
      their parent, command output): they are skipped, except blocks marked sh, bash, shell or
      console, whose commands name real scripts and files; those are checked by rule (b).
      Inline code spans are checked by rule (b) but never as links.
2. Source files (*.rs, *.py, *.sh anywhere in the tree outside target/, node_modules/, dist/,
   runs/ and .git/): every `docs/<NAME>.md` they mention must exist.
3. Section references, in all of the above: `docs/<NAME>.md §Section` (also `(§Section`, across
   a line break, and chains `§A, §B`) must name a heading of that file: the text after `§` must
   start with a heading's text (`§<section>` is a placeholder). In a Markdown file, a bare `§` followed by a capital letter refers
   to a heading of the same file (`§2.3`-style thesis sections, with a digit, are not checked).
4. Facts docs/ARCHITECTURE.md states about the code: every "protocol version N" in it is
   `PROTOCOL_VERSION` of web/src/shared/protocol.rs.
"""
from __future__ import annotations

import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Build and run output, never checked (and never counted as top-level directories).
OUTPUT_DIRS = {"target", "runs", "dist", "node_modules", ".git"}
GLOB_CHARS = set("*?{}<>$%[]…") | {"..."}
CODE_EXTENSIONS = (".rs", ".py", ".sh")
COMMAND_BLOCKS = {"sh", "bash", "shell", "console"}

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*([^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
INLINE_CODE = re.compile(r"`+[^`]*`+")
DOC_REF = re.compile(r"(?<![\w/.-])docs/[A-Za-z0-9_/.-]+?\.md(?![\w])")
SECTION_FIRST = re.compile(r"[ \t]*(?:\n[ \t]*(?://[/!]?|#)?[ \t]*)?\(?§")
SECTION_NEXT = re.compile(r",[ \t]*(?:\n[ \t]*(?://[/!]?|#)?[ \t]*)?§")
BARE_SECTION = re.compile(r"§(?=[A-Z])")
FENCE = re.compile(r"^\s*(```+|~~~+)\s*([\w+-]*)")


class Report:
    def __init__(self) -> None:
        self.passed = 0
        self.failed = 0

    def check(self, ok: bool, where: str, message: str) -> None:
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print(f"{where}: {message}")


def rel(path: str) -> str:
    return os.path.relpath(path, ROOT)


def top_level_dirs() -> set[str]:
    return {
        e for e in os.listdir(ROOT)
        if os.path.isdir(os.path.join(ROOT, e)) and e not in OUTPUT_DIRS
    }


def path_token_re(tops: set[str]) -> re.Pattern[str]:
    alts = "|".join(re.escape(t) for t in sorted(tops, key=len, reverse=True))
    # The token runs to the next space, quote, backtick, bracket or comma.
    return re.compile(r"(?<![\w/.-])(?:\./)?((?:%s)/[^\s`'\"()\[\],;]*)" % alts)


def headings(path: str, cache: dict[str, list[str]]) -> list[str]:
    if path not in cache:
        found: list[str] = []
        in_fence = False
        with open(path, encoding="utf-8") as f:
            for line in f:
                if FENCE.match(line):
                    in_fence = not in_fence
                elif not in_fence:
                    m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
                    if m:
                        found.append(m.group(1))
        cache[path] = found
    return cache[path]


def line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def check_sections(text: str, name: str, report: Report, cache: dict[str, list[str]], own: str | None) -> None:
    """Rule 3: `docs/<NAME>.md §Section` chains, and bare `§Section` in a Markdown file `own`."""
    claimed: set[int] = set()
    for m in DOC_REF.finditer(text):
        target = os.path.join(ROOT, m.group(0))
        pos = m.end()
        step = SECTION_FIRST.match(text, pos)
        while step:
            sec = step.end()
            claimed.add(sec - 1)
            if text.startswith("<", sec):  # a placeholder such as §<section>
                break
            if os.path.isfile(target):
                heads = headings(target, cache)
                best = max((h for h in heads if text.startswith(h, sec)), key=len, default=None)
                report.check(best is not None, f"{name}:{line_of(text, sec)}",
                             f"no section '{text[sec:sec + 40].splitlines()[0]}…' in {m.group(0)}")
                pos = sec + (len(best) if best else 0)
            else:
                pos = sec
            step = SECTION_NEXT.match(text, pos)
    if own is None:
        return
    heads = headings(own, cache)
    for m in BARE_SECTION.finditer(text):
        if m.start() in claimed:
            continue
        sec = m.end()
        ok = any(text.startswith(h, sec) for h in heads)
        report.check(ok, f"{name}:{line_of(text, sec)}",
                     f"no section '{text[sec:sec + 40].splitlines()[0]}…' in this file")


def check_path_token(token: str, where: str, report: Report) -> None:
    if any(c in token for c in GLOB_CHARS):
        return
    path = token.rstrip(".,:;!?")
    if not path or any(part == ".." for part in path.split("/")):
        return
    full = os.path.join(ROOT, path)
    ok = os.path.isdir(full) if path.endswith("/") else os.path.exists(full)
    report.check(ok, where, f"missing path '{path}'")


def check_markdown(path: str, report: Report, tops: set[str], cache: dict[str, list[str]]) -> None:
    name = rel(path)
    base = os.path.dirname(path)
    token_re = path_token_re(tops)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    fence: str | None = None
    checked_block = False
    for no, line in enumerate(text.splitlines(), 1):
        where = f"{name}:{no}"
        m = FENCE.match(line)
        if m and (fence is None or m.group(1).startswith(fence)):
            if fence is None:
                fence, checked_block = m.group(1)[:3], m.group(2).lower() in COMMAND_BLOCKS
            else:
                fence = None
            continue
        if fence is not None and not checked_block:
            continue
        prose = line
        if fence is None:
            # Rule (a): links outside inline code.
            outside = INLINE_CODE.sub(lambda s: " " * len(s.group(0)), line)
            for lm in LINK.finditer(outside):
                target = lm.group(1)
                if re.match(r"[A-Za-z][A-Za-z0-9+.-]*:", target) or target.startswith("#"):
                    continue
                target = re.split(r"[#?]", target, maxsplit=1)[0]
                full = os.path.normpath(os.path.join(base, target))
                report.check(os.path.exists(full), where, f"broken link '{lm.group(1)}'")
            # Link targets are not checked a second time as paths.
            prose = LINK.sub(lambda s: " " * len(s.group(0)), outside)
            # Inline code is checked as paths (rule b), link syntax inside it is not a link.
            for cm in INLINE_CODE.finditer(line):
                prose = prose[:cm.start()] + line[cm.start():cm.end()] + prose[cm.end():]
        for pm in token_re.finditer(prose):
            check_path_token(pm.group(1), where, report)
    check_sections(text, name, report, cache, path)


def code_files() -> list[str]:
    out = []
    for d, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(x for x in dirs if x not in OUTPUT_DIRS)
        out.extend(os.path.join(d, f) for f in sorted(files) if f.endswith(CODE_EXTENSIONS))
    return out


def check_code(path: str, report: Report, cache: dict[str, list[str]]) -> None:
    name = rel(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (UnicodeDecodeError, OSError):
        return
    for m in DOC_REF.finditer(text):
        ok = os.path.isfile(os.path.join(ROOT, m.group(0)))
        report.check(ok, f"{name}:{line_of(text, m.start())}", f"missing {m.group(0)}")
    check_sections(text, name, report, cache, None)


def check_architecture_facts(report: Report) -> None:
    """Rule 4: the protocol version docs/ARCHITECTURE.md names is the code's."""
    with open(os.path.join(ROOT, "web", "src", "shared", "protocol.rs"), encoding="utf-8") as f:
        code = re.search(r"pub const PROTOCOL_VERSION: u32 = (\d+);", f.read())
    report.check(code is not None, "web/src/shared/protocol.rs", "no PROTOCOL_VERSION")
    with open(os.path.join(ROOT, "docs", "ARCHITECTURE.md"), encoding="utf-8") as f:
        text = f.read()
    named = list(re.finditer(r"protocol version (\d+)", text))
    report.check(bool(named), "docs/ARCHITECTURE.md", "names no protocol version")
    for m in named:
        ok = code is not None and m.group(1) == code.group(1)
        report.check(ok, f"docs/ARCHITECTURE.md:{line_of(text, m.start())}",
                     f"protocol version {m.group(1)}, the code's is {code.group(1) if code else '?'}")


def main() -> int:
    report = Report()
    tops = top_level_dirs()
    cache: dict[str, list[str]] = {}
    docs = os.path.join(ROOT, "docs")
    markdown = [os.path.join(ROOT, "README.md")] + sorted(
        os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md")
    )
    for path in markdown:
        if os.path.isfile(path):
            check_markdown(path, report, tops, cache)
    for path in code_files():
        check_code(path, report, cache)
    check_architecture_facts(report)
    print(f"links: {report.passed} passed, {report.failed} failed")
    return 1 if report.failed else 0


if __name__ == "__main__":
    sys.exit(main())
