"""Ogg Opus files (RFC 7845) from the server's Opus packets: an identification header, a
comment header, then the audio packets in pages of about a second, each page's granule
position the 48 kHz sample count at the end of its last packet."""

from __future__ import annotations

import struct
from typing import BinaryIO, Iterable, List, Sequence, Tuple


def _crc_table() -> List[int]:
    # Ogg's CRC-32: polynomial 0x04C11DB7, not reflected, initial value 0.
    table = []
    for i in range(256):
        r = i << 24
        for _ in range(8):
            r = ((r << 1) ^ 0x04C11DB7) if r & 0x80000000 else (r << 1)
        table.append(r & 0xFFFFFFFF)
    return table


_CRC = _crc_table()


def ogg_crc(data: bytes) -> int:
    crc = 0
    for b in data:
        crc = ((crc << 8) & 0xFFFFFFFF) ^ _CRC[((crc >> 24) & 0xFF) ^ b]
    return crc


def _lacing(length: int) -> bytes:
    return bytes([255] * (length // 255) + [length % 255])


class OggOpusWriter:
    """Writes one mono 48 kHz Opus stream to a binary file object."""

    PACKETS_PER_PAGE = 50  # one second of 20 ms packets

    def __init__(self, out: BinaryIO, pre_skip: int, serial: int = 0x68766373, vendor: str = "hvcast"):
        self._out = out
        self._serial = serial
        self._sequence = 0
        self._pending: List[Tuple[bytes, int]] = []  # packets of the page being filled, granule
        head = b"OpusHead" + struct.pack("<BBHIhB", 1, 1, pre_skip, 48000, 0, 0)
        self._page([head], granule=0, flags=0x02)
        vendor_bytes = vendor.encode()
        tags = b"OpusTags" + struct.pack("<I", len(vendor_bytes)) + vendor_bytes + struct.pack("<I", 0)
        self._page([tags], granule=0, flags=0)

    def add(self, packet: bytes, end_sample: int) -> None:
        """One Opus packet, ending at 48 kHz sample `end_sample` of the stream."""
        if len(packet) == 0:
            raise ValueError("an Opus packet is never empty")
        segments = sum(len(_lacing(len(p))) for p, _ in self._pending)
        if segments + len(_lacing(len(packet))) > 255:
            self._flush(last=False)  # a page holds at most 255 lacing values
        self._pending.append((bytes(packet), end_sample))
        if len(self._pending) >= self.PACKETS_PER_PAGE:
            self._flush(last=False)

    def close(self) -> None:
        """Writes the last page (marked end of stream)."""
        self._flush(last=True)

    def _flush(self, last: bool) -> None:
        if not self._pending and not last:
            return
        packets = [p for p, _ in self._pending]
        granule = self._pending[-1][1] if self._pending else 0
        self._pending = []
        self._page(packets, granule=granule, flags=0x04 if last else 0)

    def _page(self, packets: Sequence[bytes], granule: int, flags: int) -> None:
        segments = b"".join(_lacing(len(p)) for p in packets)
        if len(segments) > 255:
            raise ValueError("too many segments for one Ogg page")
        header = struct.pack(
            "<4sBBqIIIB", b"OggS", 0, flags, granule, self._serial, self._sequence, 0, len(segments)
        )
        page = bytearray(header + segments + b"".join(packets))
        struct.pack_into("<I", page, 22, ogg_crc(bytes(page)))
        self._out.write(bytes(page))
        self._sequence += 1


def write_ogg_opus(out: BinaryIO, pre_skip: int, packets: Iterable[Tuple[bytes, int]]) -> None:
    """Writes a whole stream: (packet, end_sample) pairs in order."""
    writer = OggOpusWriter(out, pre_skip)
    for packet, end in packets:
        writer.add(packet, end)
    writer.close()
