"""The learned scheduler (python/uavsim/learned.py), trained by scripts/train-scheduler:
`uavsim run --policy py:THIS_FILE`. It loads weights.pt beside itself."""
import os

from uavsim.learned import load_policy

decide = load_policy(os.path.join(os.path.dirname(os.path.abspath(__file__)), "weights.pt"))
