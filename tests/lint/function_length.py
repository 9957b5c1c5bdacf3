#!/usr/bin/env python3
"""Functions in lib/ longer than the limit (80 lines) must say why, in the comment just above
them, with the words "Long because": a long loop split into named steps reads better, and when it
cannot be split the reason is worth a line.

Usage: function_length.py LIB_DIR [--limit N] [--list]
Exit 1 and one line per offender (file:line: name is N lines) when any long function lacks the
reason; --list prints every function over the limit, explained or not.
A function is a brace block at namespace or class scope whose header has a parameter list and
is not a class, struct, enum, namespace or initializer; lambdas and local classes count towards
the function they are in. Comments, strings and character literals are skipped.
"""
import os
import re
import sys

KEYWORDS = re.compile(r"^\s*(namespace|class|struct|enum|union|extern)\b")
CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else)\s*$")
REASON = "Long because"


def strip(text):
    """The text with comments, strings and char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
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
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(name, first line, last line) of each function in the file."""
    raw = open(path, encoding="utf-8").read()
    text = strip(raw)
    found = []
    stack = []  # for each open brace: "scope" (namespace/class) or "function"/"other"
    header_start = 0  # index where the current statement/header began
    i = 0
    line_of = lambda k: text.count("\n", 0, k) + 1
    while i < len(text):
        c = text[i]
        if c == "{":
            header = text[header_start:i]
            inside_function = any(kind == "function" for kind, _, _ in stack)
            kind = "other"
            if not inside_function:
                h = " ".join(header.split())
                if KEYWORDS.match(h) and "(" not in h.split("{")[0].split(":")[0]:
                    kind = "scope"
                elif ")" in h and not CONTROL.search(h.split("(")[0]) and not h.rstrip().endswith("=") and not re.search(r"=\s*$", h):
                    kind = "function"
                elif h.startswith("namespace") or h == "" or h.startswith("extern"):
                    kind = "scope"
            name = ""
            if kind == "function":
                m = re.search(r"([~\w:<>]+(?:operator\S*)?)\s*\(", " ".join(header.split()))
                name = m.group(1) if m else "?"
                first = line_of(header_start + len(header) - len(header.lstrip()))
            else:
                first = line_of(i)
            stack.append((kind, name, first))
            header_start = i + 1
        elif c == "}":
            if stack:
                kind, name, first = stack.pop()
                if kind == "function":
                    found.append((name, first, line_of(i)))
            header_start = i + 1
        elif c == ";":
            header_start = i + 1
        elif c == ":" and re.search(r"\b(public|private|protected)\s*$", text[header_start:i]):
            header_start = i + 1
        elif c == "#" and (i == 0 or text[i - 1] == "\n"):  # a preprocessor line is no header
            j = text.find("\n", i)
            header_start = len(text) if j < 0 else j + 1
            i = header_start
            continue
        i += 1
    return raw.split("\n"), found


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__, file=sys.stderr)
        return 64
    root, limit, listing = args[0], 80, "--list" in args
    if "--limit" in args:
        limit = int(args[args.index("--limit") + 1])
    bad = 0
    for folder, _, files in sorted(os.walk(root)):
        for f in sorted(files):
            if not f.endswith((".cpp", ".hpp")):
                continue
            path = os.path.join(folder, f)
            lines, found = functions(path)
            for name, first, last in found:
                length = last - first + 1
                if length <= limit:
                    continue
                above = "\n".join(lines[max(0, first - 9) : first - 1])
                explained = REASON in above
                if listing or not explained:
                    print(f"{path}:{first}: {name} is {length} lines" + (" (explained)" if explained else ""))
                bad += not explained
    if bad:
        print(f"function_length: {bad} function(s) over {limit} lines without a comment saying why "
              f"('{REASON} ...' just above)", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
