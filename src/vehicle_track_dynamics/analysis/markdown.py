"""Markdown helpers: pipe tables for the reports, and their HTML pages through python3-markdown."""
import html

import markdown as markdown_library


def table(header, rows, align=None):
    """A pipe table; align is a string of 'l'/'r' per column (default: first l, rest r)."""
    align = align or ('l' + 'r' * (len(header) - 1))
    sep = [':---' if a == 'l' else '---:' for a in align]

    def line(cells):
        return '| ' + ' | '.join(str(c).replace('|', '\\|') for c in cells) + ' |'
    return '\n'.join([line(header), line(sep)] + [line(r) for r in rows]) + '\n'


STYLE = """body { font-family: sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em;
  color: #222; line-height: 1.4; }
table { border-collapse: collapse; margin: 0.8em 0; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; }
th { background: #eee; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
code { background: #f4f4f4; padding: 0 0.2em; }
td:has(> strong) { background: #fdd; }"""

EXTENSIONS = ['tables', 'fenced_code']


def body_html(text):
    """The HTML of Markdown text. Raw HTML in the text is escaped, not passed through: the
    reports quote file names and messages, which must show as written."""
    converter = markdown_library.Markdown(extensions=EXTENSIONS)
    converter.preprocessors.deregister('html_block')
    converter.inlinePatterns.deregister('html')
    return converter.convert(text)


def to_html(text, title='Report'):
    """A standalone HTML page of the Markdown text."""
    return ('<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            '<title>%s</title>\n<style>\n%s\n</style>\n</head>\n<body>\n%s\n</body>\n</html>\n'
            % (html.escape(title), STYLE, body_html(text)))
