"""The pages: what a reader sees. :mod:`fricjam.pages.report` writes each study's Markdown
page, :mod:`fricjam.pages.figures` draws the figures, :mod:`fricjam.pages.claims` writes the
claims ledger, :mod:`fricjam.pages.laws` the laws page. Each page writer takes one object of
its study's numbers and calls nothing of the study.
Imports the studies and the layers below; nothing imports a page but the command line.
"""
