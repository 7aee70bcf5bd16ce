"""Checks one `--json` output (tests/app/json_outputs.sh): strict JSON, and one naming rule.

Strict: NaN, Infinity and -Infinity are not JSON; a value that is not a number must be null.
Naming: a key that names a time (t, t_*, *time*, *duration*, *seconds*, *period*) carries its unit,
seconds, as the suffix _s (t_half_s, wall_time_s, window_s), as in the run files' attributes.
"""
import json
import re
import sys

TIME = re.compile(r"^t$|^t_|time|duration|seconds|period")


def refuse_constant(name):
    raise ValueError(f"{name} is not JSON (write null)")


def keys(value, path=""):
    if isinstance(value, dict):
        for k, v in value.items():
            yield f"{path}/{k}", k
            yield from keys(v, f"{path}/{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from keys(v, f"{path}[{i}]")


def main(path):
    text = open(path).read()
    try:
        value = json.loads(text, parse_constant=refuse_constant)
    except ValueError as e:
        print(f"{path}: not strict JSON: {e}")
        return 1
    bad = [p for p, k in keys(value) if TIME.search(k) and not k.endswith("_s")]
    if bad:
        print(f"{path}: keys that name a time without the unit suffix _s: {', '.join(bad[:10])}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
