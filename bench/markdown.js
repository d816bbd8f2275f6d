// The benchmarks' Markdown tables: a row from its cells, a header with its rule line.
/** tableRow(['a', 1]) -> '| a | 1 |' */
export const tableRow = (cells) => `| ${cells.join(' | ')} |`;

/** tableHeader(['a', 'b']) -> '| a | b |\n|---|---|' */
export const tableHeader = (titles) => `${tableRow(titles)}\n|${titles.map(() => '---').join('|')}|`;
