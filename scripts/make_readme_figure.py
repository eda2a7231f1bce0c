"""Draw the README's picture, ``docs/location_ranking.png``, with the package's plotting code.

Run from the repository root::

    python scripts/make_readme_figure.py

The figure is the one of the notebook "A design study" (``notebooks/study.ipynb``): the
paper's example manipulator with the candidate backup locations of branch 0 ranked by eq. (20)
(``ftjam.plotting.plot_location_ranking``), for the study that the README's command
``python -m ftjam study --poses 100 --seed 0`` runs, and the best location's ``s_opt``. The PNG
carries no date and no version (``metadata``), so a rerun with the same matplotlib writes the
same bytes.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from ftjam.model import example_manipulator  # noqa: E402
from ftjam.plotting import plot_location_ranking, use_book_style  # noqa: E402
from ftjam.study import run_study, sample_poses  # noqa: E402

OUT = Path("docs/location_ranking.png")


def main():
    use_book_style()
    model = example_manipulator()
    study = run_study(sample_poses(100, seed=0, model=model), model, branches=[0], progress=False)
    ax = plot_location_ranking(study, 0, model=model)
    ax.figure.set_size_inches(8.5, 6.5)
    OUT.parent.mkdir(exist_ok=True)
    ax.figure.savefig(OUT, metadata={"Software": None}, bbox_inches="tight")
    plt.close(ax.figure)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
