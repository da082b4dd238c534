"""The report pages: Markdown built by analysis.markdown, rendered to HTML by python3-markdown.

The HTML is parsed back (html.parser) and checked as elements and text, not as strings, so
that the library's formatting of the page does not matter.
"""
import unittest
from html.parser import HTMLParser

import vtd_test_support  # noqa: F401  (puts src/ on the path)

from vehicle_track_dynamics.analysis import markdown as md

VOID = {'img', 'br', 'hr', 'meta'}


class Element:
    def __init__(self, tag, attrs):
        self.tag, self.attrs, self.children = tag, dict(attrs), []

    def text(self):
        return ' '.join(''.join(c if isinstance(c, str) else c.text() for c in self.children)
                        .split())

    def find_all(self, tag):
        found = [self] if self.tag == tag else []
        for c in self.children:
            if isinstance(c, Element):
                found += c.find_all(tag)
        return found


class TreeBuilder(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.root = Element('root', {})
        self.stack = [self.root]

    def handle_starttag(self, tag, attrs):
        element = Element(tag, attrs)
        self.stack[-1].children.append(element)
        if tag not in VOID:
            self.stack.append(element)

    def handle_startendtag(self, tag, attrs):
        self.stack[-1].children.append(Element(tag, attrs))

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if self.stack[-1].tag != tag:
            raise AssertionError('</%s> closes <%s>' % (tag, self.stack[-1].tag))
        self.stack.pop()

    def handle_data(self, data):
        self.stack[-1].children.append(data)


def parse(page):
    builder = TreeBuilder()
    builder.feed(page)
    builder.close()
    if len(builder.stack) != 1:
        raise AssertionError('unclosed <%s>' % builder.stack[-1].tag)
    return builder.root


def render(text):
    return parse(md.to_html(text, 'Run report: a <b> & c'))


class TableTest(unittest.TestCase):
    def test_table_cells_and_alignment(self):
        text = md.table(['Index', 'Value', 'Result'],
                        [('Q/P', '0.812', '**FAIL**'), ('dP/P', '0.310', 'pass')], 'lrl')
        page = render('## Indices\n\n' + text)
        tables = page.find_all('table')
        self.assertEqual(len(tables), 1)
        rows = tables[0].find_all('tr')
        self.assertEqual([[c.text() for c in r.find_all('th') + r.find_all('td')] for r in rows],
                         [['Index', 'Value', 'Result'], ['Q/P', '0.812', 'FAIL'],
                          ['dP/P', '0.310', 'pass']])
        aligns = [c.attrs.get('style', '') for c in rows[1].find_all('td')]
        self.assertIn('right', aligns[1])
        self.assertNotIn('right', aligns[0])
        # A failed index is <strong>, which the page's style marks red.
        self.assertEqual([s.text() for s in rows[1].find_all('strong')], ['FAIL'])
        self.assertIn('td:has(> strong)', md.STYLE)

    def test_pipe_in_a_cell_stays_in_the_cell(self):
        page = render(md.table(['Item', 'Value'], [('Definition', '|Q| / P')], 'll'))
        cells = page.find_all('td')
        self.assertEqual([c.text() for c in cells], ['Definition', '|Q| / P'])

    def test_table_after_a_paragraph(self):
        text = '1 of 2 limited indices pass.\n\n' + md.table(['a', 'b'], [(1, 2)])
        page = render(text)
        self.assertEqual(len(page.find_all('table')), 1)
        self.assertEqual(page.find_all('p')[0].text(), '1 of 2 limited indices pass.')


class InlineAndBlockTest(unittest.TestCase):
    def test_headings_lists_code_links(self):
        page = render('# Run report: run\n\n## Definitions\n\n'
                      '- Q/P: |Q| / P per wheel,\n  continued\n- second `ws1_y_m`\n\n'
                      'See [the docs](https://example.org/a?b=1&c=2) and `P_1R_N`.\n\n'
                      '```\nraw <code> & text\n```\n')
        self.assertEqual([h.text() for h in page.find_all('h1')], ['Run report: run'])
        self.assertEqual([h.text() for h in page.find_all('h2')], ['Definitions'])
        items = [li.text() for li in page.find_all('li')]
        self.assertEqual(items, ['Q/P: |Q| / P per wheel, continued', 'second ws1_y_m'])
        links = page.find_all('a')
        self.assertEqual([(a.attrs['href'], a.text()) for a in links],
                         [('https://example.org/a?b=1&c=2', 'the docs')])
        codes = [c.text() for c in page.find_all('code')]
        self.assertEqual(codes, ['ws1_y_m', 'P_1R_N', 'raw <code> & text'])
        self.assertEqual(len(page.find_all('pre')), 1)
        # Underscores inside names are not emphasis.
        self.assertEqual(page.find_all('em'), [])

    def test_image_keeps_src_and_alt(self):
        page = render('### Wheel forces\n\n![Wheel forces & Q/P](fig_wheel_forces.png)\n')
        images = page.find_all('img')
        self.assertEqual([(i.attrs['src'], i.attrs['alt']) for i in images],
                         [('fig_wheel_forces.png', 'Wheel forces & Q/P')])

    def test_special_characters_are_text(self):
        page = render('Message: <script>alert(1)</script> & s >= 50 m, a < b\n\n'
                      '<div>block</div>\n')
        self.assertEqual(page.find_all('script'), [])
        self.assertEqual(page.find_all('div'), [])
        paragraphs = [p.text() for p in page.find_all('p')]
        self.assertEqual(paragraphs, ['Message: <script>alert(1)</script> & s >= 50 m, a < b',
                                      '<div>block</div>'])

    def test_page_title_is_escaped(self):
        page = render('text\n')
        titles = page.find_all('title')
        self.assertEqual([t.text() for t in titles], ['Run report: a <b> & c'])
        self.assertEqual(page.find_all('b'), [])


if __name__ == '__main__':
    unittest.main()
