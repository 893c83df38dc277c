#!/usr/bin/env python3
"""Tests of check_results_text.py on planted texts: a matching mark passes; a mismatch, an unmarked decimal, a
wrong path and an unclosed section fail; code, references and text outside results sections are left alone."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_results_text as c  # noqa: E402

DATA = {
    "fig7": {"k1": {"mean": 0.8222, "sd": 0.1171}},
    "calibration": {"t_m": 0.000163},
    "table3": {"rows": [{"object": "A-1", "seeds_detected": 2, "d": [0.0151, 0.0204]},
                        {"object": "B", "seeds_detected": 0, "d": [0.0139]}]},
    "flag": True,
}


def problems(text):
    return c.check_text(text, DATA, "t.md")[0]


class Marks(unittest.TestCase):
    def test_matching_marks_pass(self):
        text = ("<!-- results -->\n"
                "k = 1: 82<!--fig7/k1/mean %--> +- 12%<!--fig7/k1/sd %-->, 0.16<!--calibration/t_m x1000--> mm\n"
                "<!--@table3/rows/object=A-1-->A-1: 0.015<!--d/0-->, 0.020<!--d/1-->, "
                "2<!--seeds_detected--> of 10; B: 0.014<!--/table3/rows/object=B/d/0--> (paper 0.019<!--paper-->)\n"
                "<!-- /results -->\n")
        self.assertEqual(problems(text), [])
        self.assertEqual(c.check_text(text, DATA)[1], 7)

    def test_a_mean_and_sd_pair(self):
        text = ("<!-- results -->\n"
                "k = 1: 82 +- 12%<!--fig7/k1/mean+-sd %-->, again 0.82 +- 0.12<!--fig7/k1/mean+-sd-->\n")
        self.assertEqual(problems(text + "<!-- /results -->\n"), [])
        self.assertEqual(c.check_text(text + "<!-- /results -->\n", DATA)[1], 4)
        found = problems("0.82 +- 0.13<!--fig7/k1/mean+-sd-->, 0.82 and 0.12<!--fig7/k1/mean+-sd-->")
        self.assertEqual(len(found), 2)
        self.assertIn("0.13 but results.json fig7/k1/sd gives 0.12", found[0])
        self.assertIn("needs 'MEAN +- SD'", found[1])

    def test_a_base_lasts_to_the_end_of_its_line_and_table_headers_are_labels(self):
        text = ("<!-- results -->\n| alpha = 0.8 | [0.7, 0.9) |\n|---|---|\n"
                "| A-1 <!--@table3/rows/object=A-1--> | 0.015<!--d/0--> |\n| 0.82<!--fig7/k1/mean--> | |\n"
                "<!-- /results -->\n")
        self.assertEqual(problems(text), [])
        self.assertIn("no key 'd'", problems("<!--@table3/rows/object=A-1-->\n0.015<!--d/0-->\n")[0])

    def test_a_planted_mismatch_fails(self):
        found = problems("<!-- results -->\nk = 1: 83<!--fig7/k1/mean %-->%\n<!-- /results -->\n")
        self.assertEqual(len(found), 1)
        self.assertIn("83 but results.json fig7/k1/mean gives 82", found[0])
        self.assertIn("t.md:2", found[0])

    def test_rounding_follows_the_digits_written(self):
        self.assertEqual(problems("0.8<!--fig7/k1/mean-->, 0.822<!--fig7/k1/mean-->"), [])
        self.assertEqual(len(problems("0.82<!--fig7/k1/mean x1-->, 0.823<!--fig7/k1/mean-->")), 1)

    def test_an_unmarked_number_in_a_results_section_fails(self):
        found = problems("<!-- results: fig7 -->\nk = 1: 82<!--k1/mean %--> +- 12% and 0.47 here\n<!-- /results -->\n")
        self.assertEqual(len(found), 2)
        self.assertIn("unmarked number 12%", found[0])
        self.assertIn("unmarked number 0.47", found[1])

    def test_outside_a_section_only_marks_are_checked(self):
        self.assertEqual(problems("a version 1.12, 45%, and 0.82<!--fig7/k1/mean--> checked\n"), [])
        self.assertEqual(len(problems("0.81<!--fig7/k1/mean-->\n")), 1)

    def test_code_references_integers_and_text_marks_are_not_numbers(self):
        text = ("<!-- results -->\n"
                "`--seed 1.5` and\n```\nfeeler_demo 0.5\n```\n"
                "thesis ch. 4.3, Table 6.1, Fig. 6.10; 10 seeds, 45 poses; a leaf of 0.01<!--text--> m\n"
                "<!-- /results -->\n")
        self.assertEqual(problems(text), [])

    def test_bad_paths_and_sections_are_reported(self):
        self.assertIn("no key 'k2'", problems("0.8<!--fig7/k2/mean-->")[0])
        self.assertIn("0 elements with object = C", problems("2<!--table3/rows/object=C/seeds_detected-->")[0])
        self.assertIn("not a number", problems("1<!--flag-->")[0])
        self.assertIn("not closed", problems("<!-- results -->\n")[0])
        self.assertIn("without an open section", problems("<!-- /results -->\n")[0])

    def test_the_command_fails_on_a_mismatch_and_on_a_file_without_marks(self):
        with tempfile.TemporaryDirectory() as d:
            j, good, bad, none = (os.path.join(d, n) for n in ("r.json", "good.md", "bad.md", "none.md"))
            with open(j, "w") as f:
                f.write('{"fig7": {"k1": {"mean": 0.8222}}}')
            for path, text in ((good, "0.82<!--fig7/k1/mean-->\n"), (bad, "0.83<!--fig7/k1/mean-->\n"),
                               (none, "no numbers\n")):
                with open(path, "w") as f:
                    f.write(text)
            run = lambda *files: subprocess.run([sys.executable, c.__file__, j, *files], capture_output=True, text=True)
            self.assertEqual(run(good).returncode, 0)
            self.assertEqual(run(good, bad).returncode, 1)
            self.assertIn("no marked number", run(none).stdout)


if __name__ == "__main__":
    unittest.main()
