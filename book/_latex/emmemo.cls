% The book's LaTeX class: sphinx-jupyterbook-latex's jupyterBook.cls without
% TikZ, pgf and pgfplots. jupyterBook.cls loads them (and three TikZ
% libraries) for documents that draw with them; this book does not (its
% figures are PDF files made by matplotlib), and loading them took 0.75 s of
% each of the two xelatex passes of every PDF build. Marking them as loaded
% makes \RequirePackage skip them; everything else of jupyterBook.cls is kept.
\NeedsTeXFormat{LaTeX2e}[1995/12/01]
\ProvidesClass{emmemo}[2026/12/14 jupyterBook.cls without TikZ/pgfplots]
\@namedef{ver@tikz.sty}{}
\@namedef{ver@pgf.sty}{}
\@namedef{ver@pgfplots.sty}{}
\providecommand\usetikzlibrary[1]{}
\DeclareOption*{\PassOptionsToClass{\CurrentOption}{jupyterBook}}
\ProcessOptions\relax
\LoadClass{jupyterBook}
