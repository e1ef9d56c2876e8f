<?xml version="1.0" encoding="UTF-8"?>
<!-- The style file's MIME type (docs/style-format.md): a file named *.style.json, or a file
     without a known extension whose first bytes hold the style's "format": "hair-studio-style"
     (a name ending in plain .json stays application/json: the desktops trust a matching glob
     over the contents). A kind of JSON, so programs that open JSON still offer to open it. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-hairstudio-style+json">
    <comment>Hair Studio style</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="text-x-generic"/>
    <glob pattern="*.style.json"/>
    <magic priority="60">
      <match type="string" value="&quot;hair-studio-style&quot;" offset="0:256"/>
    </magic>
  </mime-type>
</mime-info>
