"""ouster_stagger: what keeping every 4th point of the rolled cloud keeps (no bag needed)."""
import os
import sys
import types
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from pwlio_bench import ouster_stagger  # noqa: E402


class StaggerTest(unittest.TestCase):
    def test_every_4th_point_keeps_column_r_mod_4_in_row_r(self):
        rows, cols, step = 8, 16, 2
        cells = np.zeros((rows, cols, step), dtype=np.uint8)
        cells[:, :, 0] = np.arange(cols)[None, :]          # column index
        cells[:, :, 1] = np.arange(rows)[:, None]          # row index
        msg = types.SimpleNamespace(height=rows, width=cols, point_step=step,
                                    data=cells.tobytes())
        out = np.frombuffer(ouster_stagger.stagger(msg).data, dtype=np.uint8).reshape(
            rows * cols, step)
        kept = out[::4]
        for col, row in kept:
            self.assertEqual(col % 4, row % 4)
        self.assertEqual(sorted(map(tuple, out.tolist())), sorted(map(tuple, cells.reshape(
            -1, step).tolist())))  # every point kept, only moved within its row


if __name__ == "__main__":
    unittest.main()
