"""The paper's figures (Chapter 4), for the side-by-side tables, and its Table 4.7 as data."""

#: The paper's figures, for the side-by-side tables.
PAPER = {
    "table_4_2": {
        "samples": 26650,
        "feasible": 20501,
        "stable": 17367,
        "robust": 5011,
        "feasible_pct": 76.9,
        "stable_pct": 65.2,
        "robust_pct": 18.8,
        "best_Q": 0.079,
    },
    "table_4_3": {"piles": 100, "parts": 25, "candidates": 15, "top_fraction": 0.10, "grasps": 428},
    "table_4_4": {"valid_G": 8, "valid_N": 5, "p": 7.55e-25},
    "table_4_5": {"piles": 30, "parts": 13, "candidates": 3, "eta": 120, "levels": 3},
    "table_4_8": {  # level: (mean N, mean G, sigma N, sigma G, % of piles where G found more)
        1: (6.1, 56.1, 4.3, 39.7, 97),
        2: (3.4, 28.0, 2.4, 19.8, 90),
        3: (1.3, 9.8, 0.9, 7.0, 83),
    },
    "cycle_time": "on the order of minutes",
}


# Table 4.7 of the paper, per pile: clear picks and Q of the best pick for {N} and {G} at levels 1, 2, 3
# (N1 G1 N2 G2 N3 G3; Q -1 = "x", unstable; None = "n/a", no pick). The same checks run on it as on our piles.
_T47_COUNTS = """3 7 2 0 0 0|4 50 2 14 0 1|7 99 6 81 2 20|7 50 1 8 1 2|6 70 5 50 2 29|6 75 4 44 3 25|3 4 2 0 1 0|
2 52 2 43 1 23|5 39 3 20 0 3|6 88 4 80 1 31|13 135 9 84 4 27|4 20 1 8 1 2|6 27 5 5 2 0|6 56 4 20 0 1|3 41 2 18 2 11|
7 32 4 4 1 0|3 1 1 0 1 0|1 6 1 1 0 0|12 102 5 74 3 29|6 25 2 5 1 1|6 44 3 10 0 9|3 11 2 11 1 7|6 24 3 8 1 1|
9 120 5 65 1 2|6 54 3 10 1 2|10 85 5 15 2 0|12 115 5 53 2 8|10 117 6 62 2 9|8 106 5 75 2 52|3 28 2 5 0 0"""


_T47_Q = """x .06 x - - -|.049 .079 .049 .049 - .03|.049 .079 .049 .079 x .07|.049 .079 x .044 x .032|
.049 .079 .049 .079 .044 .07|.049 .079 .044 .079 .044 .076|x .035 x - x -|.044 .079 .044 .079 x .06|
.007 .072 .007 .072 - .035|.049 .079 .049 .079 x .079|.049 .079 .049 .079 .007 .061|.044 .072 .007 .04 .007 .031|
.007 .06 x .035 x -|.049 .079 .049 .049 - .03|.044 .079 .044 .076 .044 .07|.044 .076 x .035 x -|x .036 x - x -|
x .049 x .037 - -|.049 .079 .044 .079 .044 .076|.007 .049 x .034 x .051|.049 .072 x .044 - .044|x .044 x .044 x .044|
.049 .072 .007 .049 .007 .036|.049 .079 .049 .079 x .035|.049 .072 .007 .039 x .03|.049 .079 .007 .056 x -|
.049 .079 .049 .079 .007 .068|.049 .079 .007 .079 x .06|.049 .079 .044 .079 .044 .076|.007 .076 .007 .06 - -"""


def paper_table_4_7():
    """The paper's Table 4.7 in the form of our stereo piles' rows: [{"levels": {"1": {"N": [count, best Q],
    "G": [...]}, ...}}]."""
    piles = []
    for counts, qs in zip(_T47_COUNTS.replace("\n", "").split("|"), _T47_Q.replace("\n", "").split("|")):
        c = [int(v) for v in counts.split()]
        q = [None if v == "-" else -1.0 if v == "x" else float(v) for v in qs.split()]
        piles.append(
            {
                "levels": {
                    str(L): {"N": [c[2 * (L - 1)], q[2 * (L - 1)]], "G": [c[2 * L - 1], q[2 * L - 1]]}
                    for L in (1, 2, 3)
                }
            }
        )
    return piles
