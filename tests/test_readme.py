"""The README stays a five-minute read, links only files that exist, and quotes the figures page:
its figures table is what docs/results.json renders (no figure typed by hand can drift)."""
import os
import re

from parafoil_bringup.results import README_BEGIN, README_END, load, readme_block

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")


def _text():
    with open(README) as f:
        return f.read()


def test_readme_is_at_most_1500_words():
    n = len(_text().split())
    assert n <= 1500, f"README.md has {n} words (limit 1500): move depth to docs/"


def test_readme_links_only_existing_files():
    text = _text()
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    assert links
    missing = [p for p in links if not p.startswith(("http://", "https://")) and not os.path.exists(
        os.path.join(ROOT, p))]
    assert not missing, missing


def test_docs_link_only_existing_files():
    docs = os.path.join(ROOT, "docs")
    for name in os.listdir(docs):
        if name.endswith(".md"):
            with open(os.path.join(docs, name)) as f:
                for p in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", f.read()):
                    if not p.startswith(("http://", "https://")):
                        assert os.path.exists(os.path.join(docs, p)), (name, p)


def test_readme_figures_are_the_results_page():
    text = _text()
    block = text[text.index(README_BEGIN) + len(README_BEGIN):text.index(README_END)].strip()
    figures = load(os.path.join(ROOT, "docs", "results.json")).get("figures", {})
    assert figures, "docs/results.json holds no figures: run `make results`"
    assert block == readme_block(figures).strip()
    results_md = open(os.path.join(ROOT, "docs", "results.md")).read()
    assert len(results_md.split()) <= 3000
    for e in figures.values():
        assert e["command"] in results_md and e["commit"] in results_md
