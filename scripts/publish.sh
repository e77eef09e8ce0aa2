#!/usr/bin/env bash
# Puts the page on a course website: installs what is missing, builds the release page and copies
# it to DEST, a folder a static web server serves (a university home page, a project site, an
# LMS's file area). The build's URLs are relative (Trunk.toml public_url), so any folder of any
# host works; nothing runs on the server.
#
#   scripts/publish.sh ~/public_html/course/stokesbed     a local or mounted folder
#   scripts/publish.sh user@host:public_html/stokesbed    over ssh (scp)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 1 ]; then
  echo "usage: $0 DEST   (a folder, or user@host:path)" >&2
  exit 2
fi
dest=$1
bash scripts/setup.sh
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
unset RUSTFLAGS
trunk build --release
case "$dest" in
  *:*) scp -r dist/. "$dest" ;;
  *) mkdir -p "$dest" && cp -r dist/. "$dest"/ ;;
esac
echo "stokesbed: published $(ls dist | wc -l) files to $dest; open its index.html over http(s)"
