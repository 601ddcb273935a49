"""Presentation layer of the book: everything that turns nav's typed results
into text, tables and figures. The math modules of ``nav`` never import it.
May import every part of ``nav``, matplotlib and pandas; it computes nothing of its own.

Modules
-------
fmt      the one number formatter (prose glue, table cells, figure labels)
         and the display units (value in SI -> printed number)
style    matplotlib output set-up (vector, reproducible) and the figure style
chapter  the chapter helper: ``C = nav.book.chapter.start()`` loads the data
         lazily and keeps the numbers, texts, figures and tables it glues in
         the chapter record
record_schema  the results record's schema, documented once (chapter record,
         record.json), for the helper, the build and the diff tools
trace    provenance of a figure or table (``run(builder, *args, **kw)``)
errata_glue  every number the errata chapter quotes, glued from the errata
         registry under the prose's keys (``publish(C)``)
"""
