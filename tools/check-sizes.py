#!/usr/bin/env python3
"""The size rule of framework/ (docs/architecture.md#size-rule): no source file over 500 lines and
no function over 80 lines, except those listed in tools/size-exceptions.txt with their reason.

    tools/check-sizes.py [ROOT]        # exit 1 and a list when a file or function is too long

A function's length is counted as clang-tidy's readability-function-size counts LineThreshold: the
lines from its body's opening brace to its closing one. Bodies are found by a small scanner (no
compiler needed, so CI runs it in a second): comments, strings and preprocessor lines are skipped,
and a brace opens a function body when it follows a parameter list's ')' (with qualifiers such as
const, noexcept, override, a trailing return type or a constructor's initialiser list between) at
namespace or class scope. Lambdas count towards the function they are in.
"""
import pathlib
import re
import sys

FILE_LIMIT = 500
FUNCTION_LIMIT = 80
SUFFIXES = {".cpp", ".hpp", ".h", ".in"}


def code_only(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    code = "".join(out)
    # preprocessor lines (with continuations) hold no function bodies
    return re.sub(r"(?m)^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)


SCOPE = re.compile(r"^(template\s*<.*>\s*)?(\w+\s+)*(namespace|class|struct|union|enum)\b")
QUALIFIERS = re.compile(r"^(\s*(const|noexcept|override|final|mutable|volatile|try|&&?|->\s*[\w:<>,\s*&]+))*\s*$")


def closing_paren(text, open_at):
    depth = 0
    for k in range(open_at, len(text)):
        if text[k] == "(":
            depth += 1
        elif text[k] == ")":
            depth -= 1
            if depth == 0:
                return k
    return -1


def last_group(text):
    """Where the last top-level parenthesised group of `text` ends, or -1."""
    depth = 0
    for k in range(len(text) - 1, -1, -1):
        if text[k] == ")":
            if depth == 0:
                return k
            depth += 1
        elif text[k] == "(":
            depth -= 1
    return -1


def brace_kind(statement):
    """What a '{' at namespace or class scope opens, from the statement before it: 'f' a function
    body, 'i' a member's brace initialiser in a constructor's list, 's' anything else. The
    parameter list is the first group (`f(int) : a_{x}, b_(y) {` is a constructor whatever its
    initialisers) or, without an initialiser list, the last (`operator()(int) const`, a trailing
    `-> decltype(x)`, a function-try-block)."""
    text = statement.strip()
    if not text or SCOPE.match(text) or text.endswith("=") or "(" not in text:
        return "s"
    close = closing_paren(text, text.index("("))
    if close < 0:
        return "s"
    after = text[close + 1:].lstrip()
    if after.startswith(":") and not after.startswith("::"):  # an initialiser list: the body follows its last ')' or '}'
        return "f" if text[-1] in ")}" else "i"
    end = last_group(text)
    return "f" if end >= 0 and QUALIFIERS.match(text[end + 1:]) else "s"


def function_lengths(path):
    """(first line, lines) of every function body in `path`."""
    code = code_only(path.read_text(errors="replace"))
    found, stack = [], []  # per open brace: (kind, line); kind f function, s scope, i initialiser, b block
    line, boundary = 1, 0  # boundary: where the statement before the next brace starts
    for i, ch in enumerate(code):
        if ch == "\n":
            line += 1
        elif ch == "{":
            if any(kind == "f" for kind, _ in stack):
                stack.append(("b", line))
            else:
                kind = brace_kind(code[boundary:i])
                stack.append((kind, line))
                if kind != "i":
                    boundary = i + 1
        elif ch == "}" and stack:
            kind, start = stack.pop()
            if kind == "f":
                found.append((start, line - start + 1))
            if kind != "i" and not any(k == "f" for k, _ in stack):
                boundary = i + 1
        elif ch == ";" and not any(kind == "f" for kind, _ in stack):
            boundary = i + 1
    return found


def exceptions(root):
    listed = {}
    path = root / "tools" / "size-exceptions.txt"
    if path.exists():
        for raw in path.read_text().splitlines():
            entry = raw.split("#", 1)[0].strip()
            if entry:
                listed[entry] = raw
    return listed


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    allowed = exceptions(root)
    problems = []
    for path in sorted((root / "framework").rglob("*")):
        if path.suffix not in SUFFIXES or not path.is_file():
            continue
        rel = path.relative_to(root).as_posix()
        lines = path.read_text(errors="replace").count("\n")
        if lines > FILE_LIMIT and rel not in allowed:
            problems.append(f"{rel}: {lines} lines (the limit is {FILE_LIMIT})")
        for start, length in function_lengths(path):
            if length > FUNCTION_LIMIT and f"{rel}:{start}" not in allowed:
                problems.append(f"{rel}:{start}: a function of {length} lines (the limit is {FUNCTION_LIMIT})")
    for line in problems:
        print(line)
    print(f"check-sizes: {len(problems)} over the limits" + (" (exceptions: tools/size-exceptions.txt)" if problems else ""))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
