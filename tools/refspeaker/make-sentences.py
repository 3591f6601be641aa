#!/usr/bin/env python3
"""Extracts English sentences from the licence texts in /usr/share/common-licenses.

The reference-speaker corpus needs real English text so that the phone sequences (and their
timing, see make-labels.sh) are those of read speech. The licence texts ship with base-files
on every Debian machine and may be copied verbatim, so they are the source.

Rules, applied per licence file in the order of SOURCES:
  * paragraphs are split at blank lines; rule lines (---, ===) are dropped, leading
    enumerators such as "3.", "1.2." or "(a)" are removed and whitespace is normalised;
  * paragraphs are split into sentences after . ! ? followed by a capital letter;
  * a sentence is dropped if it holds an abbreviation with periods (e.g., i.e., etc.), a
    digit (section numbers, versions, dates), any character outside letters, space and
    , ; : ' " - . ? ! (brackets, URLs, e-mail addresses, paths), an all-capitals word of two
    or more letters (acronyms, shouted disclaimers) or "--", or if it does not start with a
    capital and end with . ! or ?;
  * sentences of 5-25 words are kept as they are; longer ones are cut into clauses of 5-25
    words, first at ; and :, then at commas (a clause is capitalised and ends with a period);
  * duplicates (case and punctuation ignored) keep their first occurrence;
  * the files' lists are interleaved round-robin (one from each file in turn) and the first
    --max items are written, so every licence contributes and the order is fixed.

Output: one sentence per line after a single "# from ..." header line naming the sources.
Usage: make-sentences.py [--out models/refspeaker/sentences.txt] [--max 600]
"""

import argparse
import os
import re
import sys

LICENCE_DIR = "/usr/share/common-licenses"
# Current versions of each licence, plus short permissive texts. Older versions of the same
# licences (GPL-1, LGPL-2, GFDL-1.2) are left out: they mostly repeat the newer wording.
SOURCES = [
    "GPL-3", "LGPL-3", "GPL-2", "LGPL-2.1", "Apache-2.0", "GFDL-1.3", "Artistic", "MPL-2.0",
    "MPL-1.1", "CC0-1.0", "BSD"
]
MIN_WORDS = 5
MAX_WORDS = 25

ABBREVIATIONS = ["e.g.", "i.e.", "etc.", "Inc.", "Ltd.", "U.S.", "vs.", "No.", "Mr.", "St.", "cf."]
PROTECT = "\x00"  # stands in for an abbreviation's periods so they do not end a sentence
ALLOWED = re.compile(r"^[A-Za-z ,;:'\"\-.?!]+$")
ALL_CAPS_WORD = re.compile(r"\b[A-Z]{2,}\b")
RULE_LINE = re.compile(r"\s*[-=_*#~]*\s*")
ENUMERATOR = re.compile(r"^(\(?[0-9]{1,2}(\.[0-9]{1,2})*[.)]\s+|\(?[a-zA-Z][.)]\s+)+")
SENTENCE_BREAK = re.compile(r"(?:(?<=[.!?])|(?<=[.!?][\"']))\s+(?=[\"']?[A-Z])")


def word_count(s):
    return len(s.split())


def is_clean(s):
    """True if the sentence is made of ordinary words (length is checked separately)."""
    return (PROTECT not in s and not re.search(r"[0-9]", s)
            and ALLOWED.match(s) is not None
            and ALL_CAPS_WORD.search(s) is None and "--" not in s
            and re.match(r"^[\"']?[A-Z]", s) is not None
            and re.search(r"[.!?][\"']?$", s) is not None)


def as_clause(pieces):
    """Joins pieces into a clause that reads as a sentence."""
    s = " ".join(pieces).strip()
    s = re.sub(r"[,;:]+$", "", s)
    if not re.search(r"[.!?][\"']?$", s):
        s += "."
    i = 1 if s[0] in "\"'" else 0
    return s[:i] + s[i].upper() + s[i + 1:]


def split_long(s):
    """Cuts a sentence of more than MAX_WORDS words into clauses of MIN_WORDS..MAX_WORDS."""
    if word_count(s) <= MAX_WORDS:
        return [s]
    parts = [p for p in re.split(r"(?<=[;:])\s+", s) if p]
    if len(parts) > 1:
        return [c for p in parts for c in split_long(as_clause([p]))]
    # Only commas left: greedily join comma-separated pieces while they fit.
    clauses, current = [], []
    for piece in re.split(r"(?<=,)\s+", s):
        if word_count(piece) > MAX_WORDS:  # no break inside it: give up on this stretch
            if word_count(" ".join(current)) >= MIN_WORDS:
                clauses.append(as_clause(current))
            current = []
            continue
        if current and word_count(" ".join(current + [piece])) > MAX_WORDS:
            # A stretch too short to stand alone and too long to join the piece is dropped.
            if word_count(" ".join(current)) >= MIN_WORDS:
                clauses.append(as_clause(current))
            current = []
        current.append(piece)
    if word_count(" ".join(current)) >= MIN_WORDS:
        clauses.append(as_clause(current))
    return clauses


def sentences_of(path):
    with open(path, encoding="utf-8") as f:
        text = f.read().replace("\f", "\n")
    out = []
    for paragraph in re.split(r"\n\s*\n", text):
        lines = [l.strip() for l in paragraph.split("\n") if not RULE_LINE.fullmatch(l)]
        p = re.sub(r"\s+", " ", " ".join(lines)).strip()
        p = ENUMERATOR.sub("", p)
        for a in ABBREVIATIONS:
            p = p.replace(a, a.replace(".", PROTECT))
        for s in SENTENCE_BREAK.split(p):
            s = s.strip()
            if not is_clean(s) or word_count(s) < MIN_WORDS:
                continue
            out.extend(c for c in split_long(s) if MIN_WORDS <= word_count(c) <= MAX_WORDS)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("--out", default=os.path.join(repo, "models/refspeaker/sentences.txt"))
    parser.add_argument("--max", type=int, default=600, help="number of sentences to write")
    args = parser.parse_args()

    seen = set()
    per_file = []
    for name in SOURCES:
        path = os.path.join(LICENCE_DIR, name)
        if not os.path.isfile(path):
            sys.exit(f"make-sentences: {path} is missing (it comes with Debian's base-files)")
        kept = []
        for s in sentences_of(path):
            key = re.sub(r"[^a-z ]", "", s.lower())
            if key not in seen:
                seen.add(key)
                kept.append(s)
        per_file.append(kept)

    chosen = []
    for i in range(max(len(k) for k in per_file)):
        chosen.extend(k[i] for k in per_file if i < len(k))
    chosen = chosen[:args.max]

    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(f"# from {LICENCE_DIR}/{{{','.join(SOURCES)}}} by "
                "tools/refspeaker/make-sentences.py\n")
        for s in chosen:
            f.write(s + "\n")
    words = sum(word_count(s) for s in chosen)
    print(f"make-sentences: wrote {len(chosen)} sentences ({words} words) to {args.out}")


if __name__ == "__main__":
    main()
