"""python.readme_example: runs the README's Python block as it is printed there, from the
repository's top folder (its paths are relative to it)."""
import os
import re
import sys

from support import SOURCE

with open(os.path.join(SOURCE, "README.md")) as f:
    readme = f.read()
section = readme[readme.index("\n## Python\n"):]
section = section[:section.index("\n## ", 1)]
blocks = re.findall(r"```python\n(.*?)```", section, re.S)
if len(blocks) != 1:
    sys.exit("README's Python section should hold one python block, found %d" % len(blocks))
os.chdir(SOURCE)
exec(compile(blocks[0], "README.md (Python)", "exec"), {})
print("1 passed, 0 failed")
