"""The card on a serial link: COBS/CRC framing, the SerialCard driver, and the card-side emulator."""

from console.cards.serial.driver import SerialCard, SerialCardError

__all__ = ["SerialCard", "SerialCardError"]
