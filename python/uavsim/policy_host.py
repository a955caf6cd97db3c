"""Runs a `py:FILE.py` policy for the uavsim program (docs/python.md, "Python policies").

    python3 -m uavsim.policy_host FILE.py

imports FILE.py once and answers on stdout one JSON line for each line of state JSON on stdin:
{"matching": decide(state)}, or {"error": "..."} when decide raises (its traceback goes to
stderr). The first line says whether FILE.py could be loaded: {"ready": true} or {"error": "..."}.
What the policy itself prints goes to stderr, so it cannot garble the answers.
"""
import importlib.util
import json
import os
import sys
import traceback


class NoDecide(Exception):
    pass


def load(path):
    spec = importlib.util.spec_from_file_location("uavsim_policy", path)
    module = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.dirname(os.path.abspath(path)))  # the file's own imports
    spec.loader.exec_module(module)
    decide = getattr(module, "decide", None)
    if not callable(decide):
        raise NoDecide(f"{path} defines no callable decide(state)")
    return decide


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: python3 -m uavsim.policy_host FILE.py")
    answers = os.fdopen(os.dup(sys.stdout.fileno()), "w")
    sys.stdout = sys.stderr

    def answer(message):
        # numpy's integers (a matching read off an array) as Python's; anything else as its repr,
        # which the program then refuses, naming it
        answers.write(json.dumps(message, default=lambda o: o.item() if hasattr(o, "item") else repr(o)) + "\n")
        answers.flush()

    try:
        decide = load(sys.argv[1])
    except NoDecide as e:
        answer({"error": str(e)})
        sys.exit(2)
    except Exception as e:  # anything the file raises on import is the file's problem
        traceback.print_exc()
        answer({"error": f"{type(e).__name__}: {e}"})
        sys.exit(2)
    answer({"ready": True})
    for line in sys.stdin:
        try:
            answer({"matching": decide(json.loads(line))})
        except Exception as e:
            traceback.print_exc()
            answer({"error": f"decide(state) raised {type(e).__name__}: {e}"})
            sys.exit(1)


if __name__ == "__main__":
    main()
