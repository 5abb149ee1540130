#!/bin/sh
# Regenerates configs/tokenizers/tiny.model (+ tiny.vocab) from configs/tokenizers/corpus.txt with
# the SentencePiece trainer (Debian libsentencepiece-dev). Deterministic for a given corpus and
# SentencePiece version (single-threaded training).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
c++ -std=c++17 -O1 -o "$tmp/make_tokenizer" "$here/make_tokenizer.cpp" $(pkg-config --cflags --libs sentencepiece)
"$tmp/make_tokenizer" "$root/configs/tokenizers/corpus.txt" "$root/configs/tokenizers/tiny" "${1:-512}"
