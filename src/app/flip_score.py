"""Mean FLIP (NVIDIA's perceptual error, Andersson et al. 2020) of image pairs, for
`gabortrace study filtering`. Run with the repo's .venv python (scripts/install-deps.sh
installs flip-evaluator there); never downloads anything.

usage: flip_score.py OUT.json REFERENCE TEST [REFERENCE TEST ...]
The images are the study's sRGB PNGs (what the montage shows), scored as LDR at FLIP's
default 67 pixels per degree. Writes {"flip": [mean per pair, in order], "version": ...}.
Exit 1 with a one-line message on stderr when flip_evaluator is missing or a file fails.
"""
import json
import os
import sys


def main(argv):
    if len(argv) < 4 or len(argv) % 2 != 0:
        print("usage: flip_score.py OUT.json REFERENCE TEST [REFERENCE TEST ...]", file=sys.stderr)
        return 2
    try:
        import flip_evaluator
        from importlib.metadata import version
    except ImportError as e:
        print(f"flip_evaluator is not installed in {sys.executable} ({e}); run scripts/install-deps.sh",
              file=sys.stderr)
        return 1
    scores = []
    pairs = argv[2:]
    for ref, test in zip(pairs[0::2], pairs[1::2]):
        for path in (ref, test):  # flip_evaluator itself only prints "invalid path" and exits
            if not os.path.isfile(path):
                print(f"{path}: no such image", file=sys.stderr)
                return 1
        try:
            _, mean, _ = flip_evaluator.evaluate(ref, test, "LDR")
        except Exception as e:  # a bad file: name it, no traceback
            print(f"{test}: FLIP against {ref} failed: {e}", file=sys.stderr)
            return 1
        scores.append(float(mean))
    with open(argv[1], "w") as f:
        json.dump({"flip": scores, "version": version("flip-evaluator")}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
