"""A small declared ensemble made from the paper's data file: only some garbled ids keep their candidates."""

from __future__ import annotations

import re

from bad_inputs import TEXT


def shrink(keep: tuple[str, ...], text: str = TEXT) -> str:
    """The data file with candidates declared for the ids in ``keep`` only: the term lines of every other id
    become the default reading's ('*' for the candidate R1 picks, the other candidates' lines dropped)."""
    picks = dict(re.findall(r"^(R\d) = (.*)$", text, flags=re.M))
    r1 = set(picks["R1"].split())
    out, section = [], None
    for line in text.splitlines(keepends=True):
        body = line.split("#")[0].strip()
        if body.startswith("["):
            section = body[1:-1]
        if body.startswith("["):
            pass
        elif section == "candidates" and body:
            m = re.match(r"^(R\d) = (.*)$", body)
            if m:
                labels = [lb for lb in m.group(2).split() if _id(lb) in keep]
                out.append(f"{m.group(1)} = {' '.join(labels)}\n")
                continue
            if body.split()[0] not in keep:
                continue
        elif section in ("C_l", "C_m", "C_n") and body:
            fields = body.split()
            tid, tags = fields[2], fields[3]
            if tid != "-" and tid not in keep and tags != "*":
                if tags not in r1:
                    continue
                line = line.replace(f" {tags} ", " " + "*".ljust(len(tags)) + " ", 1)
        out.append(line)
    return "".join(out)


def _id(label: str) -> str:
    return re.match(r"^([A-Z]\d+)", label).group(1)
