#!/bin/sh
# Regenerates the SDK's SentencePiece tokenizers with the SentencePiece trainer (Debian
# libsentencepiece-dev), both with make_tokenizer.cpp's settings. Deterministic for a given corpus
# and SentencePiece version (single-threaded training).
#
#   scripts/tokenizer/make_tiny_tokenizer.sh [VOCAB]     configs/tokenizers/tiny.model (+ tiny.vocab)
#                                                        from corpus.txt (task prompts)
#   scripts/tokenizer/make_tiny_tokenizer.sh vl [VOCAB]  configs/tokenizers/vl.model (+ vl.vocab) from
#                                                        vl_corpus.txt (vision-language captions + ObjTac texts)
#
# VOCAB defaults to 512. vl_corpus.txt is regenerated first when $VTLA names a built vtla binary:
#
#   VTLA=build/bin/vtla scripts/tokenizer/make_tiny_tokenizer.sh vl
#
# which runs `$VTLA datagen vl-corpus --n 2000 --seed 0 --tokenizer-text configs/tokenizers/vl_corpus.txt`
# (every train caption of the corpus' first 2000 images once, then 8 ObjTac texts per object of
# configs/datasets/objtac_objects.yaml) into a temp folder. Do not retrain tiny.model casually:
# trained policies depend on its ids.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
name=tiny
corpus="$root/configs/tokenizers/corpus.txt"
if [ "${1:-}" = vl ]; then
  name=vl
  corpus="$root/configs/tokenizers/vl_corpus.txt"
  shift
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$name" = vl ] && [ -n "${VTLA:-}" ]; then
  "$VTLA" datagen vl-corpus --n 2000 --seed 0 --out "$tmp/vl_corpus" --tokenizer-text "$corpus" --quiet
fi
c++ -std=c++17 -O1 -o "$tmp/make_tokenizer" "$here/make_tokenizer.cpp" $(pkg-config --cflags --libs sentencepiece)
"$tmp/make_tokenizer" "$corpus" "$root/configs/tokenizers/$name" "${1:-512}"
