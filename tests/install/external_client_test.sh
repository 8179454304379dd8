#!/usr/bin/env bash
# An outside project against the installed package: cmake --install into a temporary prefix, then,
# with the source and build trees hidden, configure and build external_client/ (find_package(vpr),
# vpr::client), build the same main.cc again with `pkg-config --cflags --libs vpr` only, write a
# vocabulary with the pkg-config build, start the installed vpr-matcher on a domain of the test's
# own and enrol + query through the CMake build; every query must find its own reference, score 1.
build=$1; src=$2
source "$src/tests/install/install_testing.sh"
work=$(mktemp -d /tmp/vpr_install_external.XXXXXX)
trap 'rm -rf "$work"' EXIT
vpr_install "$build" "$work/prefix"
vpr_claim_domain
cp -r "$src/tests/install/external_client" "$work/project"
cp "$src/tests/install/external_client_stage.sh" "$work/"
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
vpr_run_hidden "$(realpath "$src")" "$(realpath "$build")" "$work" \
  bash "$work/external_client_stage.sh" "$work/prefix" "$work" "$domain" "${generator[@]}"
