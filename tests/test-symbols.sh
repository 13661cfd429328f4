#!/bin/sh
# test-symbols.sh — what the libraries export, and that their files form
# layers. libtool builds each library (src/libsand.la,
# reference/libsandref.la) as a static archive and a shared library from
# the same objects. The rule:
#
#  1. Every global symbol a library defines starts with its prefix: sand_
#     for libsand, sandref_ for libsandref. Linked statically, every
#     global symbol, hidden or not, shares one namespace with the program.
#  2. A symbol of default visibility is declared in the library's public
#     header (src/sand.h, reference/sandref.h): these are the API.
#  3. Every other global symbol is shared by the library's files only: it
#     is declared SAND_INTERNAL (hidden visibility, src/internal.h) in an
#     internal header, and not in the public one. No library exports it.
#  4. The archive's files, linked by the symbols one defines and another
#     uses, form no cycle (tsort): each file calls only those below it.
#  5. The shared library exports exactly the API: every symbol of its
#     dynamic table starts with the prefix and is declared in the public
#     header, and every symbol of default visibility the objects define is
#     in it.
# Checks 1-4 read the static archive, or, in a build without one
# (--disable-static), an archive of the shared library's objects.
#
# Environment: top_srcdir, top_builddir; READELF, NM (default readelf, nm;
# NM may carry options, as libtool's "nm -B"); AR (default ar).
set -u
LC_ALL=C
export LC_ALL
: "${top_srcdir:=.}" "${top_builddir:=.}" "${READELF:=readelf}" "${NM:=nm}" "${AR:=ar}"
for tool in "$READELF" "${NM%% *}" "$AR" tsort; do
    command -v "$tool" >/dev/null 2>&1 || { echo "1..0 # SKIP $tool not found"; exit 0; }
done
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sand-test-symbols-XXXXXX") || exit 99
trap 'rm -rf "$TMP"' EXIT
n=0
failed=0
check() { # check DESCRIPTION FILE-OF-OFFENDERS: passes when the file is empty
    n=$((n + 1))
    if [ -s "$2" ]; then
        failed=$((failed + 1))
        echo "not ok $n - $1: $(tr '\n' ' ' <"$2")"
    else
        echo "ok $n - $1"
    fi
}

# The identifiers with this prefix in a header, its comments left out.
declared() { # declared HEADER PREFIX
    awk '{
        line = $0; out = ""
        while (line != "") {
            if (incomment) {
                i = index(line, "*/")
                if (!i) { line = ""; break }
                line = substr(line, i + 2); incomment = 0
            } else {
                i = index(line, "/*")
                if (!i) { out = out line; line = "" }
                else { out = out substr(line, 1, i - 1) " "; line = substr(line, i + 2); incomment = 1 }
            }
        }
        print out
    }' "$1" | grep -o "$2[A-Za-z0-9_]*" | sort -u
}

# "name visibility" of each global symbol an archive defines, less those
# a sanitizer or coverage build adds (__odr_asan.NAME, __gcov_...).
defined() { # defined ARCHIVE
    "$READELF" -sW "$1" |
        awk '($5 == "GLOBAL" || $5 == "WEAK") && $7 != "UND" && $8 != "" &&
             $8 !~ /^__(odr_asan|asan_|ubsan_|gcov_|llvm_)/ { print $8, $6 }' | sort -u
}

# Edges "definer user" between the archive's members.
uses() { # uses ARCHIVE
    $NM -A "$1" 2>/dev/null | awk '{
        split($1, a, ":"); m = a[2]
        if (NF == 3 && $2 ~ /^[TDBRVW]$/) def[$3] = m
        else if ($(NF - 1) == "U") use[m " " $NF] = 1
    } END {
        for (k in use) { split(k, b, " "); if ((b[2] in def) && def[b[2]] != b[1]) print def[b[2]], b[1] }
    }' | sort -u
}

# "name" of each symbol a shared library exports (its dynamic table), less
# those the linker adds to every shared object.
exported() { # exported SHARED-LIBRARY
    "$READELF" --dyn-syms -W "$1" |
        awk '($5 == "GLOBAL" || $5 == "WEAK") && $7 != "UND" && $8 != "" &&
             $8 !~ /^(_init|_fini|_edata|_end|__bss_start)$/ &&
             $8 !~ /^__(odr_asan|asan_|ubsan_|gcov_|llvm_)/ { sub(/@.*/, "", $8); print $8 }' | sort -u
}

# The value of a variable in a libtool .la file.
la_var() { # la_var LA NAME
    sed -n "s/^$2='\(.*\)'\$/\1/p" "$1"
}

fail_all() { # fail_all COUNT MESSAGE
    k=0
    while [ "$k" -lt "$1" ]; do
        k=$((k + 1)) n=$((n + 1)) failed=$((failed + 1)); echo "not ok $n - $2"
    done
}

lib_check() { # lib_check NAME LA HEADER PREFIX
    name=$1 la=$2 header=$3 prefix=$4
    if [ ! -f "$la" ]; then fail_all 7 "$name: $la is not built"; return; fi
    libs=$(dirname "$la")/.libs
    static=$(la_var "$la" old_library) shared=$(la_var "$la" dlname)
    if [ -n "$static" ]; then
        lib=$libs/$static
    else
        # No archive: one of the shared library's objects (libtool's .lo
        # files name them), for checks 1-4.
        lib=$TMP/$name.a
        for lo in "$(dirname "$la")"/*.lo; do
            o=$(sed -n "s/^pic_object='\(.*\)'\$/\1/p" "$lo")
            [ -n "$o" ] && "$AR" cr "$lib" "$(dirname "$lo")/$o"
        done
    fi
    if [ ! -f "$lib" ]; then fail_all 7 "$name: no objects of $la"; return; fi
    declared "$header" "$prefix" >"$TMP/decl"
    defined "$lib" >"$TMP/def"
    awk -v p="$prefix" 'index($1, p) != 1 { print $1 }' "$TMP/def" >"$TMP/bad"
    check "$name: every global symbol starts with $prefix" "$TMP/bad"
    awk '$2 == "DEFAULT" { print $1 }' "$TMP/def" | sort -u | comm -23 - "$TMP/decl" >"$TMP/bad"
    check "$name: every symbol of default visibility is declared in $(basename "$header")" "$TMP/bad"
    awk '$2 != "DEFAULT" { print $1 }' "$TMP/def" | sort -u | comm -12 - "$TMP/decl" >"$TMP/bad"
    check "$name: no hidden symbol is declared in $(basename "$header")" "$TMP/bad"
    uses "$lib" >"$TMP/edges"
    if tsort "$TMP/edges" >/dev/null 2>"$TMP/loop"; then : >"$TMP/bad"; else
        sed -n 's/^tsort: //p' "$TMP/loop" | grep -v 'contains a loop' >"$TMP/bad"
        [ -s "$TMP/bad" ] || echo "a loop" >"$TMP/bad"
    fi
    check "$name: its files form layers (no cycle of references among them)" "$TMP/bad"
    echo "# $name: $(awk '$2 == "DEFAULT"' "$TMP/def" | wc -l | tr -d ' ') public and" \
        "$(awk '$2 != "DEFAULT"' "$TMP/def" | wc -l | tr -d ' ') internal (hidden) symbols in $lib"
    if [ -z "$shared" ]; then
        # A static-only build (--disable-shared): nothing is exported.
        n=$((n + 3)); echo "ok $((n - 2)) - $name: # SKIP no shared library"
        echo "ok $((n - 1)) - $name: # SKIP no shared library"; echo "ok $n - $name: # SKIP no shared library"
        return
    fi
    so=$libs/$shared
    if [ ! -f "$so" ]; then fail_all 3 "$name: $so is not built"; return; fi
    exported "$so" >"$TMP/exp"
    awk -v p="$prefix" 'index($1, p) != 1' "$TMP/exp" >"$TMP/bad"
    check "$name: every symbol $shared exports starts with $prefix" "$TMP/bad"
    comm -23 "$TMP/exp" "$TMP/decl" >"$TMP/bad"
    check "$name: every symbol $shared exports is declared in $(basename "$header")" "$TMP/bad"
    awk '$2 == "DEFAULT" { print $1 }' "$TMP/def" | sort -u | comm -23 - "$TMP/exp" >"$TMP/bad"
    check "$name: $shared exports every symbol of default visibility its objects define" "$TMP/bad"
    echo "# $name: $shared exports $(wc -l <"$TMP/exp" | tr -d ' ') symbols"
}

echo "1..14"
lib_check libsand "$top_builddir/src/libsand.la" "$top_srcdir/src/sand.h" sand_
lib_check libsandref "$top_builddir/reference/libsandref.la" "$top_srcdir/reference/sandref.h" sandref_
[ "$failed" -eq 0 ]
