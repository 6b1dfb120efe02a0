#!/usr/bin/env python3
"""Converts a policy of the authors' released checkpoints (decisionforce/CoPO,
copo_code/copo/best_checkpoints/*.npz: the TF policy network's fc_1, fc_2, fc_out kernels and
biases, or the torch network's hidden layers and logits of the CCPPO ones) into the weights file that `copo_export --import-weights` reads.

Usage: import_authors_policy.py NPZ OUT.txt

Standard library only (an .npz is a zip of .npy arrays). The kernel of a TF dense layer is
in x out, row-major; common/nn/mlp.h keeps a layer's weight out x in, column-major: the same
flat order, so each kernel's values are copied as they are, its bias after it.
"""
import ast
import struct
import sys
import zipfile


def read_npy(data, name):
    if data[:6] != b"\x93NUMPY":
        sys.exit(f"{name}: not a .npy array")
    if data[6] == 1:
        (hlen,), off = struct.unpack("<H", data[8:10]), 10
    else:
        (hlen,), off = struct.unpack("<I", data[8:12]), 12
    header = ast.literal_eval(data[off:off + hlen].decode("latin1"))
    if header["descr"] != "<f4" or header["fortran_order"]:
        sys.exit(f"{name}: expected little-endian float32 in C order, got {header}")
    shape = header["shape"]
    count = 1
    for s in shape:
        count *= s
    body = data[off + hlen:]
    if len(body) != 4 * count:
        sys.exit(f"{name}: {len(body)} bytes for shape {shape}")
    return shape, struct.unpack(f"<{count}f", body)


def main():
    if sys.argv[1:] in (["-h"], ["--help"]):
        print(__doc__)
        return
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    arrays = {}
    with zipfile.ZipFile(sys.argv[1]) as z:
        for n in z.namelist():
            arrays[n[:-4] if n.endswith(".npy") else n] = read_npy(z.read(n), n)
    # The policy's layers, as (in x out row-major kernel, bias) pairs: TF's fc_1, fc_2, fc_out
    # with the suffix the file uses ("" or "_1"), or torch's (CCPPO) hidden layers and logits,
    # whose weights are out x in row-major and are transposed here.
    layers = None
    for suffix in ("", "_1"):
        names = [f"fc_1{suffix}", f"fc_2{suffix}", f"fc_out{suffix}"]
        keys = [next((k for k in arrays if k.endswith("/" + n + "/kernel")), None) for n in names]
        if all(keys):
            layers = [(k, arrays[k], arrays[k[:-len("kernel")] + "bias"]) for k in keys]
            break
    torch = ["_hidden_layers.0._model.0", "_hidden_layers.1._model.0", "_logits._model.0"]
    if layers is None and all(n + ".weight" in arrays for n in torch):
        layers = []
        for n in torch:
            (n_out, n_in), w = arrays[n + ".weight"]
            kernel = tuple(w[o * n_in + i] for i in range(n_in) for o in range(n_out))
            layers.append((n, ((n_in, n_out), kernel), arrays[n + ".bias"]))
    if layers is None:
        sys.exit(f"{sys.argv[1]}: no fc_1, fc_2, fc_out (TF) or hidden and logits (torch) policy "
                 f"layers among {sorted(arrays)}")
    sizes, params = [], []
    for k, ((n_in, n_out), kernel), ((b_out,), bias) in layers:
        if b_out != n_out or (sizes and sizes[-1] != n_in):
            sys.exit(f"{sys.argv[1]}: layer {k} does not chain ({n_in} x {n_out}, bias {b_out})")
        if not sizes:
            sizes.append(n_in)
        sizes.append(n_out)
        params += kernel + bias
    with open(sys.argv[2], "w") as f:
        f.write("copo-weights 1\n" + " ".join(map(str, sizes)) + "\n")
        f.write("\n".join(repr(p) for p in params) + "\n")
    print(f"{sys.argv[1]} -> {sys.argv[2]}: sizes {sizes}, {len(params)} parameters")


if __name__ == "__main__":
    main()
