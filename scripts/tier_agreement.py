#!/usr/bin/env python3
"""Forward tier against the kinematic and inverse-dynamics tiers on sweep results (issue 14).

Usage: scripts/tier_agreement.py RESULTS.csv...   (results of `gaitspace sweep` with the forward tier on)
Prints one markdown row per file: points, how many each side rejects, and where they disagree.
A point fails a side when one of the verdict's reasons names one of that side's metrics; the
reasons are the sweep's own (the CSV's `reasons` column), so nothing is judged again here.
"""
import csv
import sys

FORWARD = {"fell", "fall_time_s", "assist_force_mean_bw", "assist_force_p95_bw", "assist_torque_rms_nm_per_kg",
           "foot_slip_m_per_m", "torque_rms_nm_per_kg", "torque_peak_ratio", "saturation_frac",
           "tracking_error_deg", "tracking_error_m", "cost_of_transport"}


def sides(reasons):
    names = {r.strip().split(" ")[0] for r in reasons.split(";") if r.strip()}
    return bool(names - FORWARD), bool(names & FORWARD)


def main(paths):
    print("| results | points | rejected by kinematic + ID | by forward | by both | by forward only | by kinematic + ID only | unstable or error |")
    print("|---|---|---|---|---|---|---|---|")
    for path in paths:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        judged = [r for r in rows if r["verdict"] in ("plausible", "implausible")]
        s = [sides(r["reasons"]) for r in judged]
        print(f"| {path} | {len(rows)} | {sum(a for a, _ in s)} | {sum(b for _, b in s)} | {sum(a and b for a, b in s)} | "
              f"{sum(b and not a for a, b in s)} | {sum(a and not b for a, b in s)} | {len(rows) - len(judged)} |")


if __name__ == "__main__":
    main(sys.argv[1:])
