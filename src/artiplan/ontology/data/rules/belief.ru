# The belief follows the latest accepted perception, link by link: a link seen in $this is
# believed at its bin there; a link $this did not see keeps the bin it was last seen at.
PREFIX ap: <http://artiplan.org/ontology#>
DELETE { ?link ap:believedBin ?old . }
WHERE { $this ap:orientation ?o . ?o ap:ofLink ?link ; ap:bin [] . ?link ap:believedBin ?old . } ;
DELETE { ?link ap:believedFrom ?was . }
WHERE { $this ap:orientation ?o . ?o ap:ofLink ?link ; ap:bin [] . ?link ap:believedFrom ?was . } ;
INSERT { ?link ap:believedBin ?bin ; ap:believedFrom $this . }
WHERE { $this ap:orientation ?o . ?o ap:ofLink ?link ; ap:bin ?bin . }
