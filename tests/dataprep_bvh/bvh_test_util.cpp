#include "tests/dataprep_bvh/bvh_test_util.h"

#include <sstream>

#include "tests/common/test_env.h"

namespace mg::test {

std::string tiny_bvh() {
  return "HIERARCHY\n"
         "ROOT Hips\n"
         "{\n"
         "  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
         "  JOINT Child\n"
         "  {\n"
         "    OFFSET 0 1 0\n"
         "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    End Site\n"
         "    {\n"
         "      OFFSET 0 1 0\n"
         "    }\n"
         "  }\n"
         "}\n"
         "MOTION\n"
         "Frames: 2\n"
         "Frame Time: 0.05\n"
         "0 0 0 0 0 0 0 0 0\n"
         "1 2 3 90 0 90 0 0 0\n";
}

std::vector<double> python_bvh_fk(const std::string& path, const std::vector<int>& frames,
                                  std::string* log) {
  std::string list;
  for (int f : frames) list += std::to_string(f) + ",";
  // Written from the BVH format description, independent of the C++ parser: tokens for
  // the hierarchy, one line per frame, R_local = product of the channel rotations in file
  // order (scipy's upper-case = intrinsic sequence), p = p_parent + R_parent (offset + t).
  const std::string code = R"PY(
import numpy as np
from scipy.spatial.transform import Rotation
text = open(PATH).read().replace('\r\n', '\n').replace('\r', '\n')
head, motion = text.split('MOTION', 1)
tok = head.split()
i = tok.index('HIERARCHY') + 1
joints = []  # (parent, offset, channels)
stack = []
while i < len(tok):
    t = tok[i]
    if t in ('ROOT', 'JOINT'):
        joints.append([stack[-1] if stack else -1, None, []]); i += 2; continue
    if t == 'End':
        stack.append(None); i += 2; continue
    if t == '{':
        if stack and stack[-1] is None and tok[i - 1] == 'Site': pass
        else: stack.append(len(joints) - 1)
        i += 1; continue
    if t == '}':
        stack.pop(); i += 1; continue
    if t == 'OFFSET':
        if stack[-1] is not None: joints[stack[-1]][1] = np.array([float(x) for x in tok[i+1:i+4]])
        i += 4; continue
    if t == 'CHANNELS':
        n = int(tok[i + 1]); joints[stack[-1]][2] = tok[i+2:i+2+n]; i += 2 + n; continue
    i += 1
lines = [l for l in motion.split('\n')[3:] if l.strip()]
out = []
for f in FRAMES:
    vals = [float(x) for x in lines[f].split()]
    c = 0; R = []; P = []
    for parent, off, ch in joints:
        t = np.zeros(3); axes = ''; ang = []
        for name in ch:
            v = vals[c]; c += 1
            if name.endswith('position'): t['XYZ'.index(name[0])] = v
            else: axes += name[0]; ang.append(v)
        r = Rotation.from_euler(axes, ang, degrees=True).as_matrix() if axes else np.eye(3)
        if parent < 0: R.append(r); P.append(off + t)
        else: R.append(R[parent] @ r); P.append(P[parent] + R[parent] @ (off + t))
    out.extend(np.concatenate(P).tolist())
print(' '.join('%.10f' % x for x in out))
)PY";
  std::string prog = code;
  prog.replace(prog.find("PATH"), 4, "'" + path + "'");
  prog.replace(prog.find("FRAMES"), 6, "[" + list + "]");
  const CommandResult r = run_python(prog);
  *log = r.output;
  std::vector<double> v;
  if (r.exit_code != 0) return v;
  std::istringstream in(r.output);
  for (double x; in >> x;) v.push_back(x);
  return v;
}

}  // namespace mg::test
