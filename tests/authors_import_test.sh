#!/usr/bin/env bash
# deploy/campaign/import_authors_policy.py on small .npz files made here: a TF network (fc_1, fc_2,
# fc_out kernels, in x out) and the same network in torch's layout (out x in) give the same
# weights file, in common/nn/mlp.h's order; copo_export --import-weights takes it only under a
# config whose scene gives that many inputs.
set -uo pipefail
ROOT="$1" BUILD="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
python3 - "$TMP" <<'PY' || fail "could not write the test arrays"
import struct, sys, zipfile
def npy(shape, values):
    header = repr({"descr": "<f4", "fortran_order": False, "shape": shape}).encode()
    header += b" " * (63 - (len(header) + 10) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header + struct.pack(f"<{len(values)}f", *values)
sizes = [3, 2, 2, 4]
# Layer k's weight from input i to output o is 100k + 10i + o; its bias of o is -(100k + o).
def w(k, i, o): return 100 * k + 10 * i + o
with zipfile.ZipFile(f"{sys.argv[1]}/tf.npz", "w") as z:
    for k, name in enumerate(["fc_1", "fc_2", "fc_out"]):
        n_in, n_out = sizes[k], sizes[k + 1]
        z.writestr(f"default/{name}/kernel.npy", npy((n_in, n_out), [w(k, i, o) for i in range(n_in) for o in range(n_out)]))
        z.writestr(f"default/{name}/bias.npy", npy((n_out,), [-(100 * k + o) for o in range(n_out)]))
with zipfile.ZipFile(f"{sys.argv[1]}/torch.npz", "w") as z:
    for k, name in enumerate(["_hidden_layers.0._model.0", "_hidden_layers.1._model.0", "_logits._model.0"]):
        n_in, n_out = sizes[k], sizes[k + 1]
        z.writestr(f"{name}.weight.npy", npy((n_out, n_in), [w(k, i, o) for o in range(n_out) for i in range(n_in)]))
        z.writestr(f"{name}.bias.npy", npy((n_out,), [-(100 * k + o) for o in range(n_out)]))
# Expected: per layer the weight column-major (out x in), i.e. input-major, then the bias.
with open(f"{sys.argv[1]}/expected.txt", "w") as f:
    f.write("copo-weights 1\n3 2 2 4\n")
    for k in range(3):
        n_in, n_out = sizes[k], sizes[k + 1]
        f.write("".join(f"{float(w(k, i, o))!r}\n" for i in range(n_in) for o in range(n_out)))
        f.write("".join(f"{float(-(100 * k + o))!r}\n" for o in range(n_out)))
PY
for f in tf torch; do
  python3 "$ROOT/deploy/campaign/import_authors_policy.py" "$TMP/$f.npz" "$TMP/$f.txt" > /dev/null || fail "$f: conversion failed"
  cmp -s "$TMP/$f.txt" "$TMP/expected.txt" || fail "$f: $(diff "$TMP/$f.txt" "$TMP/expected.txt" | head)"
done
python3 -c "import zipfile; zipfile.ZipFile('$TMP/none.npz', 'w').writestr('x.npy', b'')"
python3 "$ROOT/deploy/campaign/import_authors_policy.py" "$TMP/none.npz" "$TMP/none.txt" > "$TMP/log" 2>&1 && fail "an .npz without a policy was converted"
grep -q "not a .npy array" "$TMP/log" || fail "no reason given: $(cat "$TMP/log")"
# A network that does not fit the config (hidden sizes, then inputs) is refused and nothing is
# written; an export already at --out is kept.
echo "kept" > "$TMP/p.bin"
"$BUILD/learner/copo_export" --import-weights "$TMP/tf.txt" --config "$ROOT/deploy/configs/intersection_ipo.pbtxt" \
  --out "$TMP/p.bin" > "$TMP/log" 2>&1 && fail "a policy of other hidden sizes was exported"
grep -q "hidden layers" "$TMP/log" || fail "no reason given: $(cat "$TMP/log")"
printf 'hidden: 2\n' | cat "$ROOT/deploy/configs/intersection_ipo.pbtxt" - > "$TMP/small.pbtxt"
"$BUILD/learner/copo_export" --import-weights "$TMP/tf.txt" --config "$TMP/small.pbtxt" \
  --out "$TMP/p.bin" > "$TMP/log" 2>&1 && fail "a policy of the wrong input size was exported"
grep -q "takes 3 inputs, intersection under .* gives 91" "$TMP/log" || fail "no reason given: $(cat "$TMP/log")"
[ "$(cat "$TMP/p.bin")" = kept ] || fail "a refused import replaced the file at --out"
ls "$TMP" | grep -q importing && fail "a refused import left its staged file"
echo "authors import test passed"
