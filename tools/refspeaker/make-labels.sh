#!/usr/bin/env bash
# Times the sentences of models/refspeaker/sentences.txt with Festival's English front end and
# writes one HTK label file per sentence, models/refspeaker/labels/sNNNN.lab (N = 1-based
# sentence number). One Festival process synthesizes every sentence (kal_diphone voice) and
# prints each Segment's name and end time; this script then
#   * maps Festival's "radio" phones to lipcart's default phone set: pau, h# and brth (breath)
#     become sil, the other radio phones are lipcart phones already; any other symbol stops
#     the script with its name and sentence;
#   * converts end times (s) to integer 100 ns ticks, contiguous from 0;
#   * merges adjacent silences;
#   * pads: the utterance starts and ends with at least 150 ms of silence (a leading or
#     trailing silence that is shorter is lengthened, a missing one is added).
# The label files are committed, so nothing else needs Festival. Festival is installed from
# Debian's archive when it is missing.
#
# Usage: tools/refspeaker/make-labels.sh [SENTENCES [OUT_DIR]]
set -euo pipefail
cd "$(dirname "$0")/../.."
sentences=${1:-models/refspeaker/sentences.txt}
out=${2:-models/refspeaker/labels}

if ! command -v festival >/dev/null || ! dpkg -s festvox-kallpc16k >/dev/null 2>&1; then
  echo "make-labels: installing festival and festvox-kallpc16k from Debian's archive" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get install -y festival festvox-kallpc16k
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export LC_ALL=C

# The sentences, one per line (comments and blank lines skipped), numbered from 1.
grep -v -e '^#' -e '^[[:space:]]*$' "$sentences" >"$tmp/sentences" || true
count=$(wc -l <"$tmp/sentences")
if [ "$count" -eq 0 ]; then
  echo "make-labels: no sentences in $sentences" >&2
  exit 1
fi

# One Scheme script for all sentences. In a SIOD string literal only \ and " need escaping.
awk '
  BEGIN { print "(voice_kal_diphone)" }
  {
    s = $0
    gsub(/\\/, "\\\\", s)
    gsub(/"/, "\\\"", s)
    printf "(set! utt (Utterance Text \"%s\"))\n(utt.synth utt)\n", s
    printf "(format t \"LAB %d\\n\")\n", NR
    print "(mapcar (lambda (s) (format t \"SEG %s %f\\n\" (item.name s) (item.feat s (quote end))))"
    print "        (utt.relation.items utt (quote Segment)))"
    printf "(format t \"END %d\\n\")\n", NR
  }' "$tmp/sentences" >"$tmp/label.scm"

festival -b "$tmp/label.scm" >"$tmp/festival.out"

mkdir -p "$tmp/labels"
awk -v dir="$tmp/labels" -v expected="$count" '
  BEGIN {
    # lipcart DefaultEnglishPhoneSet() (core/src/phone_set.cc) without sil.
    n = split("aa ae ah ao aw ay eh er ey ih iy ow oy uh uw ax axr ix ux " \
              "b p m f v th dh t d n s z l r sh zh ch jh y k g ng w hh hv dx nx el em en", p, " ")
    for (i = 1; i <= n; ++i) known[p[i]] = 1
    silence["pau"] = silence["h#"] = silence["brth"] = 1
    pad = 1500000  # 150 ms in 100 ns ticks
    done = 0
  }
  function fail(msg) { print "make-labels: " msg > "/dev/stderr"; failed = 1; exit 1 }
  FNR == NR { text[FNR] = $0; next }  # first input: the sentences
  $1 == "LAB" { id = $2; k = 0; last = 0; next }
  $1 == "SEG" {
    name = $2
    if (name in silence) name = "sil"
    else if (!(name in known))
      fail(sprintf("sentence %d: Festival phone \"%s\" has no lipcart phone; map it in %s",
                   id, $2, "tools/refspeaker/make-labels.sh"))
    end = int($3 * 1e7 + 0.5)
    if (end <= last) {  # a zero-length segment would be rejected by the HTK reader
      if (k > 0 && lab[k] == name) next
      fail(sprintf("sentence %d: Festival gave \"%s\" no duration (ends at %s s)", id, $2, $3))
    }
    if (k > 0 && name == "sil" && lab[k] == "sil") { e[k] = end }
    else { ++k; lab[k] = name; e[k] = end }
    last = end
    next
  }
  $1 == "END" {
    if ($2 != id || k == 0) fail(sprintf("sentence %d: no segments from Festival", $2))
    shift = 0  # leading silence
    if (lab[1] != "sil") shift = pad
    else if (e[1] < pad) shift = pad - e[1]
    file = sprintf("%s/s%04d.lab", dir, id)
    printf "# s%04d timed by Festival (kal_diphone, tools/refspeaker/make-labels.sh): %s\n",
           id, text[id] > file
    start = 0
    if (lab[1] != "sil") { printf "%d %d sil\n", 0, pad > file; start = pad }
    for (i = 1; i <= k; ++i) {
      end = e[i] + shift
      if (i == k && lab[k] == "sil" && end - start < pad) end = start + pad
      printf "%d %d %s\n", start, end, lab[i] > file
      start = end
    }
    if (lab[k] != "sil") printf "%d %d sil\n", start, start + pad > file
    close(file)
    ++done
    next
  }
  { print "make-labels: ignoring Festival output: " $0 > "/dev/stderr" }
  END {
    if (failed) exit 1
    if (done != expected) {
      printf "make-labels: Festival timed %d of %d sentences\n", done, expected > "/dev/stderr"
      exit 1
    }
  }' "$tmp/sentences" "$tmp/festival.out"

mkdir -p "$out"
rm -f "$out"/s[0-9][0-9][0-9][0-9].lab
mv "$tmp"/labels/*.lab "$out"/
echo "make-labels: wrote $count label files to $out"
