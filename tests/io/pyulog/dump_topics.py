"""Every topic of a ULog as pyulog reads it, for tests/io/ulog_reader_test.cpp.

One line per field: name, instance, field, then the values, tab-separated
(repr: the shortest text that reads back to the same double). Fields are
ulog2csv's: `_padding*` left out. Usage: dump_topics.py FILE.ulg
"""
import sys

from pyulog.core import ULog


def main():
    ulog = ULog(sys.argv[1])
    for d in ulog.data_list:
        for f in d.field_data:
            if f.field_name.startswith('_padding'):
                continue
            values = d.data[f.field_name]
            text = '\t'.join(repr(float(v)) for v in values)
            print(f'{d.name}\t{d.multi_id}\t{f.field_name}\t{f.type_str}\t{text}')


if __name__ == '__main__':
    main()
