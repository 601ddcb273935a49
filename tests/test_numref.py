"""Every ``{numref}`` of the site says the number its target shows.

The oracle is the target itself: the caption number Sphinx prints under a
figure or above a table ("Figure 3.1"), the section number of a heading
("3.5."). The reference texts are made by the numref resolver, which the book
gives a kept copy of each target page (``book/_ext/numref_cache.py``); a
resolver that saw the wrong page, or a stale one, would print another number
or none.
"""

from __future__ import annotations

import html
import re
from pathlib import Path

LINK = re.compile(r'<a class="reference internal" href="([^"#]*)#([^"]+)"><span class="std std-numref">([^<]+)</span></a>')
CAPTION = r'<(?:figure|table)\b[^>]*\bid="{id}"[^>]*>(?:(?!</figure>|</table>).)*?<span class="caption-number">([^<]+)</span>'
SECTION = (r'<span id="{id}"></span><h\d><span class="section-number">([^<]+)</span>'
           r'|<section id="{id}">\s*<h\d><span class="section-number">([^<]+)</span>')


def _shown_number(page: str, target: str) -> str | None:
    """The number the target shows: its caption number, else its section number."""
    m = re.search(CAPTION.format(id=re.escape(target)), page, re.S)
    if m:
        return m.group(1).split()[-1]
    m = re.search(SECTION.format(id=re.escape(target)), page)
    if m:
        return (m.group(1) or m.group(2)).strip().rstrip(".")
    return None


def test_numrefs_name_the_numbers_their_targets_show(html_dir: Path) -> None:
    pages = {p.name: p.read_text(encoding="utf-8") for p in html_dir.glob("*.html")}
    checked, wrong = 0, []
    for name, page in pages.items():
        for href, target, text in LINK.findall(page):
            shown = _shown_number(pages[href or name], target)
            assert shown is not None, f"{name}: the target {href}#{target} shows no number"
            checked += 1
            if html.unescape(text).split()[-1] != shown:
                wrong.append(f"{name}: '{text}' -> {href}#{target}, which shows {shown}")
    assert not wrong, "\n".join(wrong)
    assert checked >= 50, f"only {checked} numrefs found: the pattern no longer matches the site"
