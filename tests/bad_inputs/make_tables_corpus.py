#!/usr/bin/env python3
"""Writes tests/bad_inputs/tables/: one small file per failure class of the table reader
(include/quadlab/io/table.h) and expected.json, read by src/io/table_corpus_test.cc.

Each file maps to a list of cases; a case gives the reader options ("skip_bad_lines",
"max_line_bytes"), an optional check after loading ("time_column": require_increasing_time,
"gaps": detect_gaps on it, "column": a column lookup), and the outcome: "reject" (an InputError,
CLI exit code 2, whose message contains "message") or "warn" (loads "rows" rows with a warning
containing "message"). Run from anywhere: python3 tests/bad_inputs/make_tables_corpus.py
"""
import json
import os
import random

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tables")


def fw(rows):
    """Firmware log lines (SPEC.md): time s, r, PWM_4, PWM_2, gyro rate, angle; TAB, CRLF."""
    return b"".join(b"%.2f\t%d\t%d\t%d\t%.2f\t%.2f\r\n" % r for r in rows)


def fw_rows(times):
    return [(t, 25 if t >= 7 else 0, 1300 + int(100 * t) % 50, 1300 - int(100 * t) % 50,
             0.5 * t, 0.25 * t) for t in times]


GOOD = fw_rows([0.01 * k for k in range(1, 7)])
files = {}
expected = {}


def add(name, content, *cases):
    files[name] = content
    expected[name] = list(cases)


def reject(fragment, **opts):
    return dict(opts, expect="reject", exit_code=2, message=fragment)


def warn(rows, fragment, **opts):
    return dict(opts, expect="warn", exit_code=0, rows=rows, message=fragment)


add("non_numeric_cell.csv", b"time,r,x\n0,0,0.1\n0.01,0,abc\n0.02,25,0.3\n",
    reject("non_numeric_cell.csv:3: column 'x' (field 3): 'abc' is not a number"),
    warn(2, "skipped 1 malformed line (first at line 3: column 'x' (field 3): 'abc' is not a number",
         skip_bad_lines=True))
add("ragged_row.csv", b"a,b,c\n1,2,3\n4,5\n6,7,8\n",
    reject("ragged_row.csv:3: the line has 2 fields but the header (line 1) has 3 names"),
    warn(2, "1 with a wrong number of fields", skip_bad_lines=True))
add("extra_field.csv", b"1,2,3\n4,5,6,7\n8,9,10\n",
    reject("extra_field.csv:2: the line has 4 fields but the table has 3 columns"))
add("nan_cell.tsv", b"t\ty\n0\t1\n0.01\tnan\n0.02\t3\n",
    reject("nan_cell.tsv:3: column 'y' (field 2): 'nan' is not a finite number"),
    warn(2, "skipped 1 malformed line (first at line 3", skip_bad_lines=True))
add("inf_cell.csv", b"t,y\n0,1\n0.01,-Inf\n",
    reject("inf_cell.csv:3: column 'y' (field 2): '-Inf' is not a finite number"))
add("infinity_word.csv", b"t,y\n0,infinity\n1,2\n",
    reject("infinity_word.csv:2: column 'y' (field 2): 'infinity' is not a finite number"))
add("overflow.csv", b"t,y\n0,1e999\n",
    reject("overflow.csv:2: column 'y' (field 2): '1e999' is out of the range of a double"))
add("empty.csv", b"", reject("empty.csv: the file is empty"),
    reject("empty.csv: the file is empty", skip_bad_lines=True))
add("blank_lines_only.csv", b"\n \r\n\t\n", reject("blank_lines_only.csv: the file is empty"))
add("header_only.csv", b"time,r,angle\r\n",
    reject("header_only.csv: the file has a header (line 1) but no data rows"))
add("only_comments.tsv", b"# capture 3\n% nothing was logged\n\n",
    reject("only_comments.tsv: the file has only comment and blank lines, no data"))
add("time_backwards.tsv", fw(fw_rows([0.01, 0.02, 0.03, 0.02, 0.04])),
    reject("time_backwards.tsv:4: time (column 1) goes backwards: 0.02 after 0.03 at line 3",
           time_column="1"))
add("time_repeated.tsv", fw(fw_rows([0.01, 0.02, 0.02, 0.03])),
    reject("time_repeated.tsv:3: time (column 1) repeats: 0.02 as at line 2", time_column="1"))
add("garbage_bytes.tsv", fw(GOOD[:3]) + b"\xff\xfe\x03\x1b[2J\xc3\x28reset\r\n" + fw(GOOD[3:]),
    reject("garbage_bytes.tsv:4: the line has 1 field but the table has 6 columns"),
    warn(6, "skipped 1 malformed line (first at line 4", skip_bad_lines=True))
add("nul_bytes.tsv", fw(GOOD[:2]) + b"0.03\t0\t13\x00\x00\x00\t1300\t0.1\t0.2\r\n" + fw(GOOD[3:]),
    reject("nul_bytes.tsv:3: field 3: '13\\x00\\x00\\x00' is not a number"),
    warn(5, "first at line 3", skip_bad_lines=True))
add("very_long_line.csv", b"t,y\n0,1\n" + b"7" * 5000 + b"\n1,2\n",
    reject("very_long_line.csv:3: the line is longer than 256 bytes", max_line_bytes=256),
    warn(2, "1 too long", max_line_bytes=256, skip_bad_lines=True),
    reject("very_long_line.csv:3: the line has 1 field but the header (line 1) has 2 names"))
add("truncated_last_line.tsv", fw(GOOD) + b"0.07\t0\t13",
    reject("truncated_last_line.tsv:7: the line has 3 fields but the table has 6 columns "
           "(the last line, cut short?)"),
    warn(6, "skipped 1 malformed line (first at line 7", skip_bad_lines=True))
add("cut_first_line.tsv", b"1300\t1300\t0.01\t0.00\r\n" + fw(GOOD),
    reject("cut_first_line.tsv:1: the line has 4 fields but the table has 6 columns"),
    warn(6, "skipped 1 malformed line (first at line 1", skip_bad_lines=True))
add("boot_message.tsv", b"MPU6050 conectado\r\nCalibrando...\r\n" + fw(GOOD),
    reject("boot_message.tsv:1: the line has 1 field but the table has 6 columns"),
    warn(6, "skipped 2 malformed lines (first at line 1", skip_bad_lines=True))
add("boot_message_before_header.csv", b"ESC armed\ntime,r,angle\n0,0,1\n0.01,0,2\n",
    reject("boot_message_before_header.csv:1: 'ESC armed' comes before the header (line 2)"),
    warn(2, "1 before the header or data", skip_bad_lines=True))
add("utf16.csv", "t,y\n0,1\n".encode("utf-16"), reject("utf16.csv: the file is UTF-16 encoded"),
    reject("the file is UTF-16 encoded", skip_bad_lines=True))
add("empty_field.csv", b"a,b,c\n1,,3\n", reject("empty_field.csv:2: column 'b' (field 2) is empty"))
add("decimal_comma.csv", b"t;y\n0;1,5\n",
    reject("decimal_comma.csv:2: column 'y' (field 2): '1,5' is not a number"))
add("hex_number.csv", b"t,y\n0,0x1F\n", reject("column 'y' (field 2): '0x1F' is not a number"))
add("thousands_separator.csv", b"pwm_us,thrust_mN\n1100,1 000\n",
    reject("column 'thrust_mN' (field 2): '1 000' is not a number"))
add("header_repeated.csv", b"t,y\n0,1\n1,2\nt,y\n2,3\n",
    reject("header_repeated.csv:4: column 't' (field 1): 't' is not a number"),
    warn(3, "first at line 4", skip_bad_lines=True))
add("all_lines_bad.csv", b"t,y\nfoo,bar\n?,?\n",
    reject("all_lines_bad.csv:2: column 't' (field 1): 'foo' is not a number"),
    reject("all_lines_bad.csv: no valid data rows: 2 lines were skipped (first at line 2",
           skip_bad_lines=True))
add("unknown_column.csv", b"time,r,angle\n0,0,1\n",
    reject("unknown_column.csv: no column 'speed' (columns: time, r, angle)", column="speed"))
add("column_out_of_range.tsv", fw(GOOD),
    reject("column_out_of_range.tsv: no column 7 (the file has no header; columns are numbered "
           "1 to 6)", column="7"))
add("duplicate_column.csv", b"x,y,x\n0,1,2\n",
    reject("column name 'x' is ambiguous (columns 1 and 3)", column="x"))
add("dropped_samples.tsv", fw(fw_rows([0.01 * k for k in range(1, 21) if k not in (6, 7, 8, 15)])),
    warn(16, "2 gaps in column 1 (median interval 0.01 s, threshold 1.5x): 4 samples missing in "
         "total: lines 5-6", time_column="1", gaps=True))
add("bare_cr_line_ends.csv", b"t,y\r0,1\r1,2\r",
    reject("bare_cr_line_ends.csv:1: the line contains a carriage return"))
add("png_bytes.bin", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x10\x00\x00\x00\x10\x08\x02",
    reject("png_bytes.bin:1: field 1: '\\x89PNG' is not a number"))
rnd = random.Random(20240501)
add("random_bytes.bin", bytes(rnd.randrange(256) for _ in range(300)),
    reject("random_bytes.bin:"))
# Found by fuzz/fuzz_table (mode byte 0x31: max_line_bytes 10): the start of an overlong line
# quoted in the message depended on how the file was buffered. Fixed in table.cc (shown_bytes).
add("fuzz_overlong_message.csv", b"1,2,3\n" + b"9" * 300 + b"\n4,5,6\n",
    reject("fuzz_overlong_message.csv:2: the line is longer than 10 bytes (starts with "
           "'99999999999')", max_line_bytes=10))

os.makedirs(HERE, exist_ok=True)
for name, content in files.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(content)
with open(os.path.join(HERE, "expected.json"), "w") as f:
    json.dump({"about": "cases for src/io/table_corpus_test.cc; written by "
                        "tests/bad_inputs/make_tables_corpus.py",
               "files": expected}, f, indent=1, sort_keys=True)
    f.write("\n")
print(f"{len(files)} files")
