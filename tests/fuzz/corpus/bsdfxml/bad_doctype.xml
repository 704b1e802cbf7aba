<?xml version="1.0"?>
<!DOCTYPE WindowElement [
<!ENTITY x SYSTEM "file:///etc/hostname">
]>
<WindowElement>&x;</WindowElement>
