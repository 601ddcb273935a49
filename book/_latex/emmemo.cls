% The book's LaTeX class: sphinx-jupyterbook-latex's jupyterBook.cls without
% TikZ, pgf and pgfplots. jupyterBook.cls loads them (and three TikZ
% libraries) for documents that draw with them; this book does not (its
% figures are PDF files made by matplotlib), and loading them took 0.75 s of
% each of the two xelatex passes of every PDF build. Marking them as loaded
% makes \RequirePackage skip them; everything else of jupyterBook.cls is kept.
% Likewise ucharclasses, which the preamble of sphinx-jupyterbook-latex loads
% ([Latin,Greek]) without setting any font transition, so that it does
% nothing but cost 0.3 s per pass (its options are recorded so that the
% preamble's \usepackage finds no option clash).
\NeedsTeXFormat{LaTeX2e}[1995/12/01]
\ProvidesClass{emmemo}[2026/12/14 jupyterBook.cls without TikZ/pgfplots, ucharclasses]
\@namedef{ver@tikz.sty}{}
\@namedef{ver@pgf.sty}{}
\@namedef{ver@pgfplots.sty}{}
\@namedef{ver@ucharclasses.sty}{}
\@namedef{opt@ucharclasses.sty}{Latin,Greek}
\providecommand\usetikzlibrary[1]{}
\DeclareOption*{\PassOptionsToClass{\CurrentOption}{jupyterBook}}
\ProcessOptions\relax
\LoadClass{jupyterBook}
