"""Generated prose over lists (nav.book.fmt.series, nav.book.chapter.Chapter.gyro_list).

Oracles: the English list rule written out by hand for 0 to 4 items, and the
book's number formatter for the values.
"""

from types import SimpleNamespace

from nav.book import chapter, fmt, record_schema


def test_series_follows_the_english_rule():
    assert fmt.series([]) == fmt.DASH
    assert fmt.series(["a"]) == "a"
    assert fmt.series(["a", "b"]) == "a and b"
    assert fmt.series(["a", "b", "c"]) == "a, b and c"
    assert fmt.series(iter(["a", "b", "c", "d"])) == "a, b, c and d"


def _gyro_list(monkeypatch, keys, values, unit="", digits=4, pattern="{value} ({name})"):
    """The text ``C.gyro_list`` glues for gyros ``keys`` (names "Gyro <KEY> (model)")."""
    monkeypatch.setattr(chapter, "RECORD", record_schema.ChapterRecord())
    C = chapter.Chapter(".")
    C.__dict__["A"] = SimpleNamespace(gyros=[SimpleNamespace(key=k, name=f"Gyro {k.upper()} (model)") for k in keys])
    C.gyro_list("k", values, unit, digits, pattern)
    return chapter.RECORD.values["k"]["text"]


def test_gyro_list_keeps_the_gyro_order_and_grows_with_the_list(monkeypatch):
    two = _gyro_list(monkeypatch, "yx", {"y": 9.4385, "x": 52.509}, "m/s", 3, "{value} m/s ({name})")
    assert two == "9.44 m/s (Gyro Y) and 52.5 m/s (Gyro X)"
    three = _gyro_list(monkeypatch, "xyz", {"x": 1.0, "y": 2.0, "z": 3.0}, "km", 2, "{value} km ({name})")
    assert three == "0.001 km (Gyro X), 0.002 km (Gyro Y) and 0.003 km (Gyro Z)"  # exact values print as given
    assert _gyro_list(monkeypatch, "x", {"x": 0.5}) == "0.5 (Gyro X)"
    assert _gyro_list(monkeypatch, "xy", None, pattern="the {name}") == "the Gyro X and the Gyro Y"
