"""The pages: what a reader sees. :mod:`fricjam.pages.report` writes each study's Markdown
page, :mod:`fricjam.pages.figures` draws the figures, :mod:`fricjam.pages.claims` writes the
claims ledger. Imports the studies and the layers below; nothing imports a page but the
command line.
"""
