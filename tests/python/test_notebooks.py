"""The notebooks of examples/: stored with their outputs stripped, and each runs to the end
under nbclient with the built package (run by ctest: python.test_notebooks)."""
import glob
import os
import unittest

import nbformat
from nbclient import NotebookClient

SRC = os.environ["FINGERING_SOURCE_DIR"]
EXAMPLES = os.path.join(SRC, "examples")
NOTEBOOKS = sorted(glob.glob(os.path.join(EXAMPLES, "*.ipynb")))


class Notebooks(unittest.TestCase):
    def test_there_are_notebooks(self):
        self.assertGreaterEqual(len(NOTEBOOKS), 3)

    def test_outputs_are_stripped(self):
        for path in NOTEBOOKS:
            nb = nbformat.read(path, as_version=4)
            nbformat.validate(nb)
            for cell in nb.cells:
                if cell.cell_type == "code":
                    self.assertEqual(cell.outputs, [], f"{path}: a cell has outputs")
                    self.assertIsNone(cell.execution_count, f"{path}: a cell has a count")

    def test_each_runs(self):
        os.environ.setdefault("MPLBACKEND", "Agg")
        for path in NOTEBOOKS:
            with self.subTest(notebook=os.path.basename(path)):
                nb = nbformat.read(path, as_version=4)
                NotebookClient(nb, timeout=300, kernel_name="python3",
                               resources={"metadata": {"path": EXAMPLES}}).execute()
                errors = [o for c in nb.cells if c.cell_type == "code"
                          for o in c.outputs if o.output_type == "error"]
                self.assertEqual(errors, [])
                # Every code cell ran (a kernel that died would leave counts unset).
                self.assertTrue(all(c.execution_count for c in nb.cells
                                    if c.cell_type == "code"))


if __name__ == "__main__":
    unittest.main()
