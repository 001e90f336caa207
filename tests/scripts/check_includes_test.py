"""scripts/check-includes.py on a small tree: a header of a linked target is allowed, one of a
target not linked fails naming the file, the header and the owner; headers are owned by the
source of the same name, by their folder, or wholesale by an interface target."""

import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "check-includes.py")


class IncludeRule(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.gen = os.path.join(self.root, "gen")
        files = {
            "lib/store.h": "#pragma once\n",
            "lib/store.cpp": '#include "lib/store.h"\n',
            "lib/inline_only.h": "#pragma once\n",
            "math/vec.h": "#pragma once\n",
            "app/main.cpp": '#include "lib/store.h"\n#include "lib/inline_only.h"\n#include "math/vec.h"\n',
            "other/main.cpp": '#include <vector>\n#include "lib/store.h"\n',
            "other/helper.h": '#include "math/vec.h"\n',
            "other/helper.cpp": '#include "helper.h"\n',
            "gen/api/v1/service.pb.cc": "",
            "gen/api/v1/service.pb.h": "",
            "client/main.cpp": '#include "api/v1/service.pb.h"\n',
        }
        for rel, text in files.items():
            path = os.path.join(self.root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(text)

    def tearDown(self):
        self.dir.cleanup()

    def check(self, targets):
        listing = os.path.join(self.root, "targets.txt")
        with open(listing, "w") as f:
            for name, sources, links, folder in targets:
                paths = ";".join(os.path.join(self.root, s) for s in sources)
                f.write(f"{name}\t{paths}\t{';'.join(links)}\t{os.path.join(self.root, folder)}\n")
        return subprocess.run([sys.executable, SCRIPT, listing, self.root, self.gen],
                              capture_output=True, text=True)

    def test_headers_of_linked_targets_pass(self):
        done = self.check([
            ("lib", ["lib/store.cpp"], [], "lib"),
            ("math", [], [], "math"),
            ("app", ["app/main.cpp"], ["lib", "math"], "app"),
            ("api", ["gen/api/v1/service.pb.cc"], [], "gen"),
            ("client", ["client/main.cpp"], ["api"], "client"),
        ])
        self.assertEqual(done.returncode, 0, done.stdout)

    def test_a_header_of_a_target_not_linked_fails_naming_it(self):
        done = self.check([
            ("lib", ["lib/store.cpp"], [], "lib"),
            ("math", [], [], "math"),
            ("other", ["other/main.cpp", "other/helper.cpp"], [], "other"),
            ("api", ["gen/api/v1/service.pb.cc"], [], "gen"),
            ("client", ["client/main.cpp"], [], "client"),
        ])
        self.assertEqual(done.returncode, 1)
        out = done.stdout
        self.assertIn("other/main.cpp (target other) includes lib/store.h, a header of lib", out)
        self.assertIn("other/helper.h (target other) includes math/vec.h, a header of math", out,
                      "a target's own headers are checked too")
        self.assertIn("client/main.cpp (target client) includes api/v1/service.pb.h", out,
                      "generated headers belong to the target compiling them")
        self.assertNotIn("<vector>", out)


if __name__ == "__main__":
    unittest.main()
