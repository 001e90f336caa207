"""Runs a notebook's code cells in order in one namespace, as a kernel would (no Jupyter needed),
and shows each cell's last value as Jupyter would pick it (a JPEG for a frame). Exits non-zero
on the first cell that raises.

    python3 run_notebook.py NOTEBOOK.ipynb
"""

import ast
import sys

import nbformat


def run(path: str) -> int:
    nb = nbformat.read(path, as_version=4)
    namespace: dict = {"__name__": "__main__"}
    for number, cell in enumerate(nb.cells, 1):
        if cell.cell_type != "code":
            continue
        tree = ast.parse(cell.source, filename=f"{path} cell {number}")
        last = tree.body.pop() if tree.body and isinstance(tree.body[-1], ast.Expr) else None
        exec(compile(tree, f"{path} cell {number}", "exec"), namespace)
        if last is not None:
            value = eval(compile(ast.Expression(last.value), f"{path} cell {number}", "eval"), namespace)
            if hasattr(value, "_repr_jpeg_"):
                print(f"[cell {number}] image/jpeg, {len(value._repr_jpeg_())} bytes: {value!r}")
            elif value is not None:
                print(f"[cell {number}] {value!r}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(run(sys.argv[1]))
