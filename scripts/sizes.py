#!/usr/bin/env python3
# The size rules of the developer guide: no C++ source file above 600 lines, no function above
# 120 lines unless the comment right above it says why ("Long by design: ..."). Lists what breaks
# them and exits 1, or exits 0. Reads the project's own sources (lib/third_party and the web
# viewer's tests excepted); clang-formatted code is assumed (definitions start a line).
#   scripts/sizes.py [--functions N] [--files N] [FILE...]
import os
import re, sys

def strip(src):
    out = []; i = 0; n = len(src)
    while i < n:
        c = src[i]
        if src.startswith('//', i):
            j = src.find('\n', i); j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:j])); i = j
        elif c == 'R' and i + 1 < n and src[i + 1] == '"' and (i == 0 or not (src[i-1].isalnum() or src[i-1] == '_')):
            k = src.find('(', i + 2); delim = src[i + 2:k]
            j = src.find(')' + delim + '"', k); j = n if j < 0 else j + len(delim) + 2
            out.append('""' + re.sub(r'[^\n]', ' ', src[i + 2:j])); i = j
        elif c == '"' or (c == "'" and not (i > 0 and src[i-1].isalnum())):
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == '\\' else 1
            out.append(c + ' ' * (j - i - 1) + c); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)

def functions(path):
    src = strip(open(path, encoding='utf-8', errors='replace').read())
    # Preprocessor lines out.
    src = re.sub(r'(?m)^[ \t]*#.*(\\\n.*)*$', lambda m: re.sub(r'[^\n]', ' ', m.group(0)), src)
    stack = []  # (kind, start_line, name)
    last = 0  # index after the last ; { }
    found = []
    for i, c in enumerate(src):
        if c in ';{}':
            if c == '{':
                head = src[last:i]
                inside_fn = any(k == 'fn' for k, _, _ in stack)
                if inside_fn:
                    kind = 'inner'
                elif re.search(r'\b(namespace|extern)\b', head):
                    kind = 'ns'
                elif re.match(r'\s*(template\s*<.*>\s*)?(class|struct|union|enum)\b', head, re.S) and ')' not in head.split(':')[0]:
                    kind = 'class'
                elif re.search(r'\)\s*(const|noexcept|override|final|mutable|->[^{]*|\s|:[^{]*)*$', head, re.S) and not re.search(r'=\s*\[', head):
                    kind = 'fn'
                else:
                    kind = 'other'
                stripped = head.lstrip()
                start = src.count('\n', 0, last + (len(head) - len(stripped))) + 1
                name = re.sub(r'\s+', ' ', stripped.split('(')[0]).strip()[-60:]
                stack.append((kind, start, name))
            elif c == '}' and stack:
                kind, start, name = stack.pop()
                if kind == 'fn':
                    end = src.count('\n', 0, i) + 1
                    found.append((end - start + 1, start, name))
            last = i + 1
    return found

def explained(lines, start):
    # The comment block right above line `start` (1-based) says why the function is long.
    i = start - 2
    while i >= 0 and lines[i].lstrip().startswith('//'):
        if 'Long by design' in lines[i]:
            return True
        i -= 1
    return False


def sources(root):
    for top in ('lib', 'tools', 'tests', 'bench', 'fuzz'):
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            rel = os.path.relpath(folder, root)
            dirs[:] = sorted(d for d in dirs
                             if os.path.join(rel, d) not in ('lib/third_party', 'tests/web'))
            for f in sorted(files):
                if f.endswith(('.cpp', '.h', '.hpp', '.cc')):
                    yield os.path.join(folder, f)


args = sys.argv[1:]
fn_limit, file_limit = 120, 600
if args[:1] == ['--functions']: fn_limit = int(args[1]); args = args[2:]
if args[:1] == ['--files']: file_limit = int(args[1]); args = args[2:]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
broken = 0
for path in args or sources(root):
    text = open(path, encoding='utf-8', errors='replace').read()
    lines = text.split('\n')
    shown = os.path.relpath(path, root)
    if text.count('\n') > file_limit:
        print(f'{shown}: {text.count(chr(10))} lines (at most {file_limit})')
        broken += 1
    for length, start, name in functions(path):
        if length > fn_limit and not explained(lines, start):
            print(f'{shown}:{start}: {name}: {length} lines (at most {fn_limit} without a '
                  '"Long by design" comment)')
            broken += 1
sys.exit(1 if broken else 0)
