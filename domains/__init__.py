"""Domain files shipped with Tabula (installed as ``tabula.domains``); see domains/README.md."""
