#!/usr/bin/env python3
"""The conformance pack (../shared/conformance) as part of the test suite.

Two steps, so that ctest has one test per scene image:

  pack_test.py render  --pack P --bin B --work W scene.rib
      copies the scene's folder to W/<folder>/<scene>/, compiles its .sl files with giles,
      renders the scene with `buffy render` there (a render test, a ctest fixture);
  pack_test.py compare --pack P --work W --expect E scene.rib image
      converts W/.../<image>.<ext> to PNG exactly as the pack's references were converted (the
      pack's own tools/make_refs.py does it) and applies the pack's rule: pass when the image is
      at least 30 dB against a reference that counts. Which references count comes from
      expectations.txt (E): by default both, when they agree (>= 30 dB with each other);
      `aqsis` or `pixie` where the pack's README says the other one is wrong; `pending REASON`
      for a feature not built yet (the test is skipped with that reason when it fails, and says
      so loudly when it already passes); `review REASON` where no reference is right.

Exit status: 0 pass, 1 fail; a skipped test prints "CONFORMANCE-SKIP:" (ctest's skip pattern).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import types

THRESH = 30.0
MARK = "== pack_test:"  # separates the sections of convert_and_diff's oiiotool output


def load_pack_tools(pack):
    sys.path.insert(0, os.path.join(pack, "tools"))
    import make_refs  # the pack's Display parsing, PNG conversion and oiiotool diff
    return make_refs


def work_dir(work, scene):
    folder, rib = os.path.split(scene)
    return os.path.join(work, folder, rib[:-4])


def render(a):
    w = work_dir(a.work, a.scene)
    folder = os.path.dirname(a.scene)
    shutil.rmtree(w, ignore_errors=True)
    shutil.copytree(os.path.join(a.pack, folder), w,
                    ignore=lambda d, n: [x for x in n if x.endswith((".png", ".log"))])
    giles = os.path.join(a.bin, "giles")
    for n in sorted(os.listdir(w)):
        if n.endswith(".sl"):
            p = subprocess.run([giles, n], cwd=w, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            if p.returncode != 0:
                print(p.stdout.decode("utf-8", "replace"))
                print("giles failed on %s" % n)
                return 1
    cmd = [os.path.join(a.bin, "buffy"), "render", os.path.basename(a.scene)]
    p = subprocess.run(cmd, cwd=w, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    print(p.stdout.decode("utf-8", "replace"))
    # A scene may rightly report errors (the lenient/ scenes); the images decide.
    return 0


def expectation(path, scene, image):
    """(kind, reason) for the image: kind in agree, aqsis, pixie, pending, review."""
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            words = line.split(None, 3)
            if len(words) < 3:
                raise SystemExit("%s: cannot read line: %s" % (path, line))
            if words[0] == scene and words[1] in (image, "*"):
                return words[2], (words[3] if len(words) > 3 else "")
    return "agree", ""


def refs_agreement(pack, scene, image):
    """The pack's own Aqsis-vs-Pixie PSNR for the image (results.json), in dB, or None."""
    with open(os.path.join(pack, "results.json")) as f:
        return json.load(f).get(scene, {}).get("compare", {}).get(image, {}).get("psnr")


def parse_diff(out):
    """One `oiiotool A B --diff` report, read exactly as the pack's make_refs.diff reads it."""
    psnr = re.search(r"Peak SNR = ([-0-9.einf]+)", out)
    mx = re.search(r"Max error\s+=\s+([0-9.e-]+)", out)
    res = {"psnr": None, "max_error": None}
    if psnr:
        v = psnr.group(1)
        res["psnr"] = float("inf") if "inf" in v else round(float(v), 2)
    elif "identical" in out or "PASS" in out and "Max error" not in out:
        res["psnr"] = float("inf")
    if mx:
        res["max_error"] = round(float(mx.group(1)), 4)
    elif res["psnr"] == float("inf"):
        res["max_error"] = 0.0
    if res["psnr"] is None:
        res["error"] = out.strip().splitlines()[-1] if out.strip() else "diff failed"
    return res


def diff_all(png, refs):
    """make_refs.diff(png, ref) for every ref, in one oiiotool process (each oiiotool start maps
    ~260 shared libraries): `oiiotool png ref1 --diff --pop ref2 --diff ...`."""
    if not refs:
        return []
    cmd = ["oiiotool", png]
    for i, ref in enumerate(refs):
        cmd += (["--pop"] if i else []) + [ref, "--diff"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = p.stdout.decode("utf-8", "replace")
    blocks = out.split("Computing diff of")[1:]
    if len(blocks) != len(refs):
        return [parse_diff(out) if len(refs) == 1 else {"psnr": None, "error": out.strip() or "diff failed"}
                for _ in refs]
    return [parse_diff(b) for b in blocks]


def to_png_commands(mr, src, dst, mode, rest, info):
    """The oiiotool command lines the pack's make_refs.to_png(src, dst, mode, rest) runs for an
    image whose `oiiotool --info -v` report is info: its own code, with subprocess.run recorded
    instead of run (the first call is the --info one, answered with info)."""
    calls = []

    def run(cmd, **kw):
        calls.append(list(cmd))
        return types.SimpleNamespace(returncode=0, stdout=info.encode() if len(calls) == 1 else b"")
    real = mr.subprocess
    mr.subprocess = types.SimpleNamespace(run=run, PIPE=subprocess.PIPE, STDOUT=subprocess.STDOUT)
    try:
        mr.to_png(src, dst, mode, rest)
    finally:
        mr.subprocess = real
    return calls


def convert_and_diff(mr, src, png, mode, rest, refs):
    """make_refs.to_png(src, png, mode, rest), then diff_all(png, refs): the same oiiotool
    operations in one oiiotool process instead of three (each start maps ~260 shared libraries,
    ~0.5 CPU-s). to_png reads `oiiotool --info -v src` first and picks the conversion from it, so
    the one process converts src every way to_png can (each variant to its own PNG, read back
    and diffed like the final PNG), prints src's --info -v report last, and the variant whose
    command to_png would run for that report is kept as png. Anything unexpected (an oiiotool
    error, a to_png that works differently) falls back to the three processes. Returns
    diff_all's list, or None when src cannot be converted (to_png failed)."""
    probes = ["", "full/display size", "uint16", "full/display size uint16"]
    variants = []  # (conversion command, its PNG)
    for info in probes:
        calls = to_png_commands(mr, src, png, mode, rest, info)
        if (len(calls) != 2 or calls[0] != ["oiiotool", "--info", "-v", src] or
                calls[1][0] != "oiiotool" or calls[1][-2:] != ["-o", png]):
            variants = None
            break
        if all(c != calls[1] for c, _ in variants):
            variants.append((calls[1], "%s.v%d.png" % (png[:-4], len(variants))))
    if variants:
        cmd = ["oiiotool"]
        for k, (conv, out) in enumerate(variants):
            if os.path.exists(out):
                os.remove(out)
            cmd += conv[1:-1] + [out, "--echo", "%s variant %d" % (MARK, k), out]
            for i, ref in enumerate(refs):
                cmd += (["--pop"] if i else []) + [ref, "--diff"]
        cmd += ["--echo", "%s info" % MARK, "--info", "-v", src]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        sections = p.stdout.decode("utf-8", "replace").split(MARK + " ")
        info = sections[-1][len("info\n"):] if sections[-1].startswith("info\n") else None
        chosen = None
        if info is not None and len(sections) == len(variants) + 2:
            want = to_png_commands(mr, src, png, mode, rest, info)[1]
            chosen = next((k for k, (conv, _) in enumerate(variants) if conv == want), None)
        kept = chosen is not None and os.path.exists(variants[chosen][1])
        if kept:
            os.replace(variants[chosen][1], png)
        for _, out in variants:
            if os.path.exists(out):
                os.remove(out)
        if kept:
            blocks = sections[1 + chosen].split("Computing diff of")[1:]
            if len(blocks) == len(refs):
                return [parse_diff(b) for b in blocks]
    # The pack's own three steps.
    if not mr.to_png(src, png, mode, rest)[0]:
        return None
    return diff_all(png, refs)


def compare(a):
    mr = load_pack_tools(a.pack)
    kind, reason = expectation(a.expect, a.scene, a.image)
    w = work_dir(a.work, a.scene)
    folder = os.path.dirname(a.scene)
    with open(os.path.join(a.pack, a.scene)) as f:
        displays = [d for d in mr.displays(f.read()) if os.path.splitext(d[0])[0] == a.image]
    if not displays:
        print("%s writes no image %s" % (a.scene, a.image))
        return 1
    fname, _, mode, rest = displays[0]
    src, png = os.path.join(w, fname), os.path.join(w, a.image + ".test.png")
    psnr = {}
    refs = [(r, os.path.join(a.pack, folder, "%s.%s.png" % (a.image, r))) for r in mr.RENDERERS]
    refs = [(r, f) for r, f in refs if os.path.exists(f)]
    results = convert_and_diff(mr, src, png, mode, rest, [f for _, f in refs]) if os.path.exists(src) else None
    if results is not None:
        for (r, _), res in zip(refs, results):
            psnr[r] = res.get("psnr")
    else:
        print("no image: %s" % src)
    refs = [r for r in mr.RENDERERS if os.path.exists(os.path.join(a.pack, folder, "%s.%s.png" % (a.image, r)))]
    only = kind.split(":", 1)[1] if ":" in kind else kind
    kind = kind.split(":", 1)[0]
    if only in ("aqsis", "pixie"):
        counted = [only]
    elif kind == "agree" and len(refs) == 2:
        agree = refs_agreement(a.pack, a.scene, a.image)
        if agree is None or agree < THRESH:
            print("CONFORMANCE-SKIP: the references disagree (%s dB) and expectations.txt names "
                  "no right one for %s %s" % (agree, a.scene, a.image))
            return 0
        counted = refs
    else:
        counted = refs
    best = max([psnr.get(r) or -1.0 for r in counted] or [-1.0])
    line = "%s %s: %s (need >= %g dB against %s)" % (
        a.scene, a.image, ", ".join("%s %s dB" % (r, psnr.get(r)) for r in refs) or "no image",
        THRESH, " or ".join(counted))
    print(line)
    ok = best >= THRESH
    if kind == "pending":
        if ok:
            print("NOTE: passes although expectations.txt lists it pending (%s): make it a real test" % reason)
            return 0
        print("CONFORMANCE-SKIP: pending: %s" % reason)
        return 0
    if kind == "review":
        print("CONFORMANCE-SKIP: review: %s" % reason)
        return 0
    print("pass" if ok else "FAIL")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("step", choices=["render", "compare"])
    ap.add_argument("--pack", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--bin")
    ap.add_argument("--expect")
    ap.add_argument("scene")
    ap.add_argument("image", nargs="?")
    a = ap.parse_args()
    return render(a) if a.step == "render" else compare(a)


if __name__ == "__main__":
    sys.exit(main())
